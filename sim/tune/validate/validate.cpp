#include "validate.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "qsmf/gated_stage.hpp"
#include "qsmf/registry/make_filter.hpp"
#include "qsmf/tune/format.hpp"
#include "qsmf/tune/kalman_ratio.hpp"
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

Tuned tuned_with(const Recording& r, Score score, Objective objective, bool gated = false) {
  Options o;
  o.sentinels = r.cls->sentinels;
  o.score = score;
  o.objective = objective;
  o.gated_stage = gated;
  const auto t0 = std::chrono::steady_clock::now();
  Tuned t;
  t.result = tune(r.trace.u, r.trace.T, o);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.setting = run(r, sentinel_classes(r.trace.u, o.sentinels), t.result.F, t.result.alpha,
                  t.result.hold_sentinels);
  return t;
}

// What the truth-seeing grids share: every sample but the held sentinels scored against the
// truth as the level (and the truth's derivative as x2's reference), from the tenth the tables
// leave out; the truth's range R, the decades of c = F T^2 searched below it, T^2. Neither copied
// nor moved: st holds a span of cls.
struct TruthScoring {
  TruthScoring(const Recording& r, const std::vector<SampleClass>& held) : cls(held) {
    const auto& tr = r.trace;
    double lo = tr.truth[0], hi = tr.truth[0];
    for (double x : tr.truth) {
      lo = std::fmin(lo, x);
      hi = std::fmax(hi, x);
    }
    R = hi - lo > 0 ? hi - lo : 1.0;
    decades = 2 * std::log10(double(tr.size()));
    T2 = tr.T * tr.T;
    for (SampleClass& c : cls)
      if (c != SampleClass::sentinel) c = SampleClass::impulse;
    st.u = tr.u;
    st.T = tr.T;
    st.cls = cls;
    st.level = tr.truth;
    st.dref = tr.truth_d;
    st.to2 = tr.size();
    st.from = size_t(std::ceil(0.1 * double(tr.size())));
    st.to = tr.size();
  }
  TruthScoring(const TruthScoring&) = delete;
  TruthScoring& operator=(const TruthScoring&) = delete;
  std::vector<SampleClass> cls;
  ScoreSetup st;
  double R = 1, decades = 0, T2 = 0;
};

// The gated stage (qsmf/gated_stage.hpp) as a user runs it: started at the first sample it
// accepts (reset), the sentinels held (refused: every state holds) or fed as values.
Setting run_gated(const Recording& r, const std::vector<SampleClass>& cls, double F, double alpha,
                  bool hold, double ratio, double gate) {
  const auto& tr = r.trace;
  qsmf::GatedStage<double> g{{{F, alpha, tr.T}, ratio, gate}};
  std::vector<double> y(tr.size()), dy(tr.size());
  bool started = false;
  for (size_t k = 0; k < tr.size(); ++k) {
    const double x = filter_input(tr.u[k], cls[k], hold);
    if (!started && std::isfinite(x) && std::fabs(x) <= qsmf::GatedStage<double>::max_sample) {
      g.reset(x);
      started = true;
    } else {
      g.step(x);
    }
    y[k] = g.value();
    dy[k] = g.derivative();
  }
  Setting s{F, alpha, hold, rmse_after_warmup(y, tr.truth), rmse_after_warmup(dy, tr.truth_d)};
  s.ratio = ratio;
  return s;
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
  const TruthScoring ts(r, cls);
  const ScoreSetup& st = ts.st;
  const double R = ts.R, decades = ts.decades, T2 = ts.T2;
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

// The stage's oracle: the best x2 of the velocity stage over qsmf's c (3 per decade over the x2
// oracle's range), alpha in {1, 2, 4, 8} and Kalata's index Lambda = ratio T^2 from 1e-8 to 1000
// (1 per decade), then around the best c +-1/6 decade at 24 per decade for every alpha of the
// x2 oracle's list and Lambda +-1/2 decade at 8 per decade (each pass spans the previous one's
// spacing), then +-1/24 at 96 and +-1/8 at 32; the tuner's stage setting is a point of the
// first grid.
// Scored as oracle() scores x2 (the truth's derivative as the reference, no Stein terms).
Setting stage_oracle(const Recording& r, const std::vector<SampleClass>& cls, bool hold,
                     const Setting& tuned) {
  const TruthScoring ts(r, cls);
  const ScoreSetup& st = ts.st;
  const double R = ts.R, decades = ts.decades, T2 = ts.T2;
  struct P {
    double e, a, l;
  };
  Setting best{0, 0, hold, nan, std::numeric_limits<double>::infinity()};
  P at{0, 1, 0};
  auto grid = [&](const std::vector<P>& ps) {
    std::vector<Candidate> c;
    for (const P& p : ps)
      c.push_back({R * std::pow(10.0, -p.e) / T2, p.a, hold, std::pow(10.0, p.l) / T2});
    std::vector<CandidateSums> sums(c.size());
    score_candidates(st, c, sums);
    for (size_t i = 0; i < c.size(); ++i) {
      if (!sums[i].valid || sums[i].n2 == 0) continue;
      const double rmse2 = std::sqrt(sums[i].stage.fit2 / double(sums[i].n2));
      if (rmse2 < best.rmse2) {
        best = {c[i].F, c[i].alpha, hold, std::sqrt(sums[i].off / double(sums[i].masked)), rmse2};
        best.ratio = c[i].ratio;
        at = ps[i];
      }
    }
  };
  constexpr double l_hi = 3 - 1e-9;
  std::vector<P> ps;
  for (int i = 0; i <= int(decades * 3); ++i)
    for (double a : {1.0, 2.0, 4.0, 8.0})
      for (double l = -8; l <= l_hi; l += 1) ps.push_back({i / 3.0, a, l});
  // The tuner's own stage setting too, so that the refinement starts from the better of the two
  // (the coarse grid can miss a narrow basin the tuner found).
  if (tuned.ratio > 0 && tuned.hold == hold)
    ps.push_back({std::log10(R / (tuned.F * T2)), tuned.alpha, std::log10(tuned.ratio * T2)});
  grid(ps);
  for (const auto& [de, dl, every] :
       {std::tuple{1.0 / 24, 1.0 / 8, true}, std::tuple{1.0 / 96, 1.0 / 32, false}}) {
    const P b = at;
    ps.clear();
    for (double a : every ? std::vector<double>{1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8}
                          : std::vector<double>{b.a})
      for (int i = -4; i <= 4; ++i)
        for (int j = -4; j <= 4; ++j)
          if (const double l = b.l + j * dl; l >= -8 && l <= l_hi)
            ps.push_back({b.e + i * de, a, l});
    grid(ps);
  }
  return best;
}

// x1 and x2 of a registry filter on the recording, the sentinels held (NaN) or fed as values.
Setting run_spec(const Recording& r, const std::vector<SampleClass>& cls, registry::Spec spec,
                 bool hold) {
  const auto& tr = r.trace;
  qsmf::Status st = qsmf::Status::ok;
  const std::unique_ptr<registry::AnyFilter> f = registry::make_filter(spec, &st);
  if (!f) return {nan, nan, hold, nan, nan};
  std::vector<double> x(tr.size()), y(tr.size()), dy(tr.size());
  for (size_t j = 0; j < x.size(); ++j) x[j] = filter_input(tr.u[j], cls[j], hold);
  f->run(x.data(), nullptr, y.data(), dy.data(), x.size());
  return {nan, nan, hold, rmse_after_warmup(y, tr.truth), rmse_after_warmup(dy, tr.truth_d)};
}

// The least x1 and x2 RMSEs of a registry filter over a list of parameter sets, both ways of
// feeding the sentinels where there are any (x1's and x2's best may be different sets).
struct Best {
  double x1 = std::numeric_limits<double>::infinity(), x2 = x1;
  size_t i1 = 0, i2 = 0;
};
Best best_over(const Recording& r, const std::vector<SampleClass>& cls, registry::Kind kind,
               const std::vector<std::vector<double>>& params) {
  Best b;
  for (bool hold : {false, true}) {
    if (hold && r.cls->sentinels.empty()) break;
    for (size_t i = 0; i < params.size(); ++i) {
      const Setting s = run_spec(r, cls, {kind, registry::NumberType::f64, params[i], {}}, hold);
      if (s.rmse < b.x1) b.x1 = s.rmse, b.i1 = i;
      if (s.rmse2 < b.x2) b.x2 = s.rmse2, b.i2 = i;
    }
  }
  return b;
}

// Every comparator's own best, by a grid that sees the truth (issue 20 item 7; with `all`, else
// the Kalman filter's alone): the Kalman filter
// on the input (Lambda = ratio T^2 at 8 per decade from 1e-8 to 1000, then 64 per decade around
// each best), the running median (odd windows growing by about 1.4 to 4095), Butterworth (cutoff
// at 8 per decade from 1/(N T) to 0.45/T) and 1-euro (min cutoff on the same grid at 4 per decade,
// beta 0 and 10^-3 to 10^2 over the truth's largest speed at 2 per decade, d_cutoff 1 Hz).
void comparator_oracles(const Recording& r, const std::vector<SampleClass>& cls, bool all,
                        Row& row) {
  const double T = r.trace.T, N = double(r.trace.size());
  std::vector<std::vector<double>> p;
  for (double l = -8; l <= 3 - 1e-9; l += 1.0 / 8) p.push_back({std::pow(10.0, l) / (T * T), T});
  Best k = best_over(r, cls, registry::Kind::kalman, p);
  for (const size_t which : {k.i1, k.i2}) {
    const double l0 = std::log10(p[which][0] * T * T);
    std::vector<std::vector<double>> q;
    for (int j = -8; j <= 8; ++j)
      if (const double l = l0 + j / 64.0; j != 0 && l >= -8 && l <= 3 - 1e-9)
        q.push_back({std::pow(10.0, l) / (T * T), T});
    const Best kq = best_over(r, cls, registry::Kind::kalman, q);
    k.x1 = std::fmin(k.x1, kq.x1);
    k.x2 = std::fmin(k.x2, kq.x2);
  }
  row.oracle_kalman1 = {nan, nan, false, k.x1, nan};
  row.oracle_kalman2 = {nan, nan, false, nan, k.x2};
  if (!all) return;
  p.clear();
  for (double w = 3; w <= 4095; w = std::fmax(w + 2, std::round(w * 1.4 / 2) * 2 + 1))
    p.push_back({w, T});
  const Best med = best_over(r, cls, registry::Kind::median, p);
  row.oracle_median = med.x1;
  row.oracle_median2 = med.x2;
  std::vector<double> cut;
  for (double l = std::log10(1 / (N * T)); l <= std::log10(0.45 / T); l += 1.0 / 8)
    cut.push_back(std::pow(10.0, l));
  p.clear();
  for (double fc : cut) p.push_back({fc, T});
  const Best bw = best_over(r, cls, registry::Kind::butterworth, p);
  row.oracle_butterworth = bw.x1;
  row.oracle_butterworth2 = bw.x2;
  double vmax = 0;
  for (double v : r.trace.truth_d) vmax = std::fmax(vmax, std::fabs(v));
  p.clear();
  for (size_t i = 0; i < cut.size(); i += 2) {
    p.push_back({T, cut[i], 0.0, 1.0});
    for (double l = -3; l <= 2 + 1e-9; l += 0.5)
      if (vmax > 0) p.push_back({T, cut[i], std::pow(10.0, l) / vmax, 1.0});
  }
  const Best oe = best_over(r, cls, registry::Kind::one_euro, p);
  row.oracle_one_euro = oe.x1;
  row.oracle_one_euro2 = oe.x2;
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
  row.tuned_velocity = row.tuned_stage = row.kalman_tuned = row.oracle_stage = none;
  row.tuned_gated = row.tuned_ungated = none;
  row.oracle_kalman1 = row.oracle_kalman2 = none;
  row.oracle_median = row.oracle_butterworth = row.oracle_one_euro = nan;
  Result derivative_result;
  if (which.value) {
    const Tuned t = tuned_with(r, Score::sure, Objective::value);
    row.tuned = t.setting;
    row.tune_seconds = t.seconds;
    row.warnings = t.result.warnings;
    row.tuned_json = to_json(t.result);
    row.expected_rmse = t.result.diag.expected_rmse;
  }
  if (which.derivative) {
    const Tuned t = tuned_with(r, Score::sure, Objective::derivative, which.estimators);
    row.tuned_d = t.setting;
    row.tune_seconds_d = t.seconds;
    row.expected_rmse2 = t.result.diag.expected_rmse_x2;
    derivative_result = t.result;
    if (!which.value) row.warnings = t.result.warnings;
  }
  if (which.estimators) {
    // The objective derivative's velocity choice (tuned above when it ran).
    Tuned t;
    if (which.derivative) {
      t.result = derivative_result;
      t.setting = row.tuned_d;
    } else {
      t = tuned_with(r, Score::sure, Objective::derivative, true);
    }
    const VelocityChoice& v = t.result.velocity;
    const std::vector<SampleClass> held = sentinel_classes(r.trace.u, r.cls->sentinels);
    if (v.ratio > 0) {
      std::vector<double> x2;
      const std::vector<double> y = run_stage(
          r.trace.u, held, r.trace.T, {v.F, v.alpha, t.result.hold_sentinels, v.ratio}, &x2);
      row.tuned_stage = {v.F, v.alpha, t.result.hold_sentinels, rmse_after_warmup(y, r.trace.truth),
                         rmse_after_warmup(x2, r.trace.truth_d)};
      row.tuned_stage.ratio = v.ratio;
    }
    if (v.gated.ratio > 0) {
      row.tuned_gated = run_gated(r, held, v.gated.F, v.gated.alpha, t.result.hold_sentinels,
                                  v.gated.ratio, v.gated.gate);
      row.gated_gate = v.gated.gate;
      row.gated_expected = v.gated.expected_rmse;
    }
    row.stage_chosen = v.stage && !v.gated_chosen;
    row.gated_chosen = v.gated_chosen;
    row.stage_ratio = v.ratio;
    row.tuned_ungated = v.stage ? row.tuned_stage : t.setting;
    row.tuned_velocity = v.gated_chosen ? row.tuned_gated : row.tuned_ungated;
    // The Kalman filter on the input without the truth: kalman_ratio over the tuner's mask, the
    // sentinels held (a user who knows them refuses them; the impulses go in as values).
    Options o;
    o.sentinels = r.cls->sentinels;
    row.kalman_ratio =
        qsmf::tune::kalman_ratio(r.trace.u, r.trace.T, make_mask(r.trace.u, o)).ratio;
    row.kalman_tuned = run_spec(
        r, held,
        {registry::Kind::kalman, registry::NumberType::f64, {row.kalman_ratio, r.trace.T}, {}},
        !r.cls->sentinels.empty());
    row.oracle_stage = stage_oracle(r, held, false, row.tuned_stage);
    if (!r.cls->sentinels.empty()) {
      const Setting h = stage_oracle(r, held, true, row.tuned_stage);
      if (h.rmse2 < row.oracle_stage.rmse2) row.oracle_stage = h;
    }
    comparator_oracles(r, held, which.comparators, row);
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
