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
  std::vector<double> x2;
  const std::vector<double> y = run_filter(tr.u, cls, tr.T, {F, alpha, hold}, &x2);
  return {F, alpha, hold, rmse_after_warmup(y, tr.truth), rmse_after_warmup(x2, tr.truth_d)};
}

struct Tuned {
  Setting setting;
  Result result;
  double seconds = 0;
};

Tuned tuned_with(const Recording& r, Score score, Objective objective) {
  Options o;
  o.sentinels = r.cls->sentinels;
  o.score = score;
  o.objective = objective;
  const auto t0 = std::chrono::steady_clock::now();
  Tuned t;
  t.result = tune(r.trace.u, r.trace.T, o);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.setting = run(r, sentinel_classes(r.trace.u, o.sentinels), t.result.F, t.result.alpha,
                  t.result.hold_sentinels);
  return t;
}

// The oracles: log10(c) on a grid of 24 per decade from the truth's range R (c = R) down to
// R / N^2, alpha in {1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8}; then 96 per decade over +-1/24
// decade around the best, at its alpha, for x1 and for x2 each. The RMSEs come from the tuner's
// scoring loop with every sample "masked", the truth as the level and the truth's derivative as
// x2's reference, which sums exactly (x1 - truth)^2 and (x2 - truth')^2 over the same window as
// rmse_after_warmup, for a whole grid in one pass (tests/sim/tune checks the two agree).
struct Oracles {
  Setting x1, x2;
  std::vector<std::pair<double, double>> all;  // (x1, x2 RMSE) of every candidate scored
};

Oracles oracle(const Recording& r, const std::vector<SampleClass>& cls, bool hold) {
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
  st.dref = tr.truth_d;
  st.to2 = tr.size();
  st.from = size_t(std::ceil(0.1 * double(tr.size())));
  st.to = tr.size();
  const double big = std::numeric_limits<double>::infinity();
  Oracles best{{0, 0, hold, big, big}, {0, 0, hold, big, big}, {}};
  double e_best[2] = {0, 0};
  auto run_grid = [&](const std::vector<std::pair<double, double>>& ea) {
    std::vector<Candidate> c;
    for (const auto& [e, a] : ea) c.push_back({R * std::pow(10.0, -e) / T2, a, hold});
    std::vector<CandidateSums> sums(c.size());
    score_candidates(st, c, sums);
    for (size_t i = 0; i < c.size(); ++i) {
      if (!sums[i].valid || sums[i].masked == 0) continue;
      const double rmse = std::sqrt(sums[i].off / double(sums[i].masked));
      const double rmse2 = std::sqrt(sums[i].fit2 / double(sums[i].n2));
      best.all.emplace_back(rmse, rmse2);
      if (rmse < best.x1.rmse) {
        best.x1 = {c[i].F, c[i].alpha, hold, rmse, rmse2};
        e_best[0] = ea[i].first;
      }
      if (rmse2 < best.x2.rmse2) {
        best.x2 = {c[i].F, c[i].alpha, hold, rmse, rmse2};
        e_best[1] = ea[i].first;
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
    if (i != 0) {
      ea.emplace_back(e_best[0] + i / 96.0, best.x1.alpha);
      ea.emplace_back(e_best[1] + i / 96.0, best.x2.alpha);
    }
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

Row validate(const Recording& r, const Which& which) {
  Row row;
  row.cls = r.cls->name;
  row.seed = r.seed;
  row.recommended = r.cls->recommended;
  row.samples = r.trace.size();
  row.T = r.trace.T;
  const std::vector<SampleClass> cls = sentinel_classes(r.trace.u, r.cls->sentinels);
  const Setting none{nan, nan, false, nan, nan};
  row.tuned = row.tuned_d = row.tuned_b = row.predicted = row.predicted_d = none;
  if (which.value) {
    const Tuned t = tuned_with(r, Score::sure, Objective::value);
    row.tuned = t.setting;
    row.tune_seconds = t.seconds;
    row.warnings = t.result.warnings;
    row.tuned_json = to_json(t.result);
    row.expected_rmse = t.result.diag.expected_rmse;
  }
  if (which.derivative) {
    const Tuned t = tuned_with(r, Score::sure, Objective::derivative);
    row.tuned_d = t.setting;
    row.tune_seconds_d = t.seconds;
    row.expected_rmse2 = t.result.diag.expected_rmse_x2;
    if (!which.value) row.warnings = t.result.warnings;
  }
  if (which.both) {
    const Tuned t = tuned_with(r, Score::sure, Objective::both);
    row.tuned_b = t.setting;
    row.tune_seconds_b = t.seconds;
    row.both_served = t.result.both.served;
  }
  if (which.prediction && which.value)
    row.predicted = tuned_with(r, Score::prediction, Objective::value).setting;
  if (which.prediction && which.derivative)
    row.predicted_d = tuned_with(r, Score::prediction, Objective::derivative).setting;
  const Oracles raw = oracle(r, cls, false);
  row.oracle_raw = raw.x1;
  row.oracle = raw.x1;
  row.oracle2 = raw.x2;
  std::vector<std::pair<double, double>> all = raw.all;
  if (!r.cls->sentinels.empty()) {
    const Oracles h = oracle(r, cls, true);
    if (h.x1.rmse < row.oracle.rmse) row.oracle = h.x1;
    if (h.x2.rmse2 < row.oracle2.rmse2) row.oracle2 = h.x2;
    all.insert(all.end(), h.all.begin(), h.all.end());
  }
  // The best compromise that sees the truth: the least of max(x1 / x1-oracle, x2 / x2-oracle).
  row.oracle_both = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : all)
    row.oracle_both =
        std::fmin(row.oracle_both, std::fmax(a / row.oracle.rmse, b / row.oracle2.rmse2));
  double amax = 0;
  for (double a : r.trace.truth_dd) amax = std::fmax(amax, std::fabs(a));
  if (amax > 0)
    row.old_rule = run(r, cls, 10 * amax, 4, false);
  else
    row.old_rule = {nan, 4, false, nan, nan};
  return row;
}

}  // namespace qsmf::tune::validate
