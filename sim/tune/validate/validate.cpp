#include "validate.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "qsmf/tune/format.hpp"
#include "qsmf/tune/mask.hpp"
#include "qsmf/tune/score.hpp"

namespace qsmf::tune::validate {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Sample classes as the oracle and the old rule feed them: only the sentinels matter (held or
// not); everything else goes to the filter as it is.
std::vector<SampleClass> sentinel_classes(const std::vector<double>& u,
                                          const std::vector<double>& sentinels) {
  std::vector<SampleClass> c(u.size(), SampleClass::kept);
  for (size_t k = 0; k < u.size(); ++k)
    for (double s : sentinels)
      if (u[k] == s) c[k] = SampleClass::sentinel;
  return c;
}

Setting run(const Recording& r, const std::vector<SampleClass>& cls, double F, double alpha,
            bool hold) {
  const auto& tr = r.trace;
  const std::vector<double> y = run_filter(tr.u, cls, tr.T, {F, alpha, hold});
  return {F, alpha, hold, rmse_after_warmup(y, tr.truth)};
}

Setting tuned_with(const Recording& r, Score score, Row& row, bool record) {
  Options o;
  o.sentinels = r.cls->sentinels;
  o.score = score;
  const auto t0 = std::chrono::steady_clock::now();
  const Result res = tune(r.trace.u, r.trace.T, o);
  if (record) {
    row.tune_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.warnings = res.warnings;
    row.tuned_json = to_json(res);
    row.expected_rmse = res.diag.expected_rmse;
  }
  return run(r, sentinel_classes(r.trace.u, o.sentinels), res.F, res.alpha, res.hold_sentinels);
}

// The oracle: log10(c) on a grid of 24 per decade from the truth's range R (c = R) down to
// R / N^2, alpha in {1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8}; then 96 per decade over +-1/24
// decade around the best, at its alpha. The RMSEs come from the tuner's scoring loop with every
// sample "masked" and the truth as the level, which sums exactly (x1 - truth)^2 over the same
// window as rmse_after_warmup, for a whole grid in one pass (tests/sim/tune checks the two agree).
Setting oracle(const Recording& r, const std::vector<SampleClass>& cls, bool hold) {
  const auto& tr = r.trace;
  double lo = tr.truth[0], hi = tr.truth[0];
  for (double x : tr.truth) {
    lo = std::fmin(lo, x);
    hi = std::fmax(hi, x);
  }
  const double R = hi - lo > 0 ? hi - lo : 1.0;
  const double decades = 2 * std::log10(double(tr.size()));
  const double T2 = tr.T * tr.T;
  std::vector<SampleClass> all(cls);
  for (SampleClass& c : all)
    if (c != SampleClass::sentinel) c = SampleClass::impulse;
  ScoreSetup st;
  st.u = tr.u;
  st.T = tr.T;
  st.cls = all;
  st.level = tr.truth;
  st.from = size_t(std::ceil(0.1 * double(tr.size())));
  st.to = tr.size();
  Setting best{0, 0, hold, std::numeric_limits<double>::infinity()};
  double e_best = 0;
  auto run_grid = [&](const std::vector<std::pair<double, double>>& ea) {
    std::vector<Candidate> c;
    for (const auto& [e, a] : ea) c.push_back({R * std::pow(10.0, -e) / T2, a, hold});
    std::vector<CandidateSums> sums(c.size());
    score_candidates(st, c, sums);
    for (size_t i = 0; i < c.size(); ++i) {
      if (!sums[i].valid || sums[i].masked == 0) continue;
      const double rmse = std::sqrt(sums[i].off / double(sums[i].masked));
      if (rmse < best.rmse) {
        best = {c[i].F, c[i].alpha, hold, rmse};
        e_best = ea[i].first;
      }
    }
  };
  const double alphas[] = {1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8};
  std::vector<std::pair<double, double>> ea;
  for (int i = 0; i <= int(decades * 24); ++i)
    for (double a : alphas) ea.emplace_back(i / 24.0, a);
  run_grid(ea);
  ea.clear();
  for (int i = -4; i <= 4; ++i)
    if (i != 0) ea.emplace_back(e_best + i / 96.0, best.alpha);
  run_grid(ea);
  return best;
}

}  // namespace

double rmse_after_warmup(const std::vector<double>& y, const std::vector<double>& truth) {
  const size_t from = size_t(std::ceil(0.1 * double(y.size())));
  double s = 0;
  for (size_t k = from; k < y.size(); ++k) s += (y[k] - truth[k]) * (y[k] - truth[k]);
  return std::sqrt(s / double(y.size() - from));
}

Row validate(const Recording& r) {
  Row row;
  row.cls = r.cls->name;
  row.seed = r.seed;
  row.recommended = r.cls->recommended;
  row.samples = r.trace.size();
  row.T = r.trace.T;
  const std::vector<SampleClass> cls = sentinel_classes(r.trace.u, r.cls->sentinels);
  row.tuned = tuned_with(r, Score::sure, row, true);
  row.predicted = tuned_with(r, Score::prediction, row, false);
  row.oracle_raw = oracle(r, cls, false);
  row.oracle = row.oracle_raw;
  if (!r.cls->sentinels.empty()) {
    const Setting h = oracle(r, cls, true);
    if (h.rmse < row.oracle.rmse) row.oracle = h;
  }
  double amax = 0;
  for (double a : r.trace.truth_dd) amax = std::fmax(amax, std::fabs(a));
  if (amax > 0)
    row.old_rule = run(r, cls, 10 * amax, 4, false);
  else
    row.old_rule = {nan, 4, false, nan};
  return row;
}

}  // namespace qsmf::tune::validate
