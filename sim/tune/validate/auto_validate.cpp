#include "auto_validate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "qsmf/auto_filter.hpp"
#include "qsmf/tune/score.hpp"
#include "qsmf/tune/tune.hpp"
#include "validate.hpp"

namespace qsmf::tune::validate {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// alpha as qsmf-sim's scenarios default it: AutoFilter keeps the alpha it is given.
constexpr double auto_alpha = 4;
constexpr size_t K = 8;

bool is_sentinel(double u, const std::vector<double>& sentinels) {
  return std::find(sentinels.begin(), sentinels.end(), u) != sentinels.end();
}

struct AutoRun {
  std::vector<double> x1, x2;
  unsigned switches = 0;
  std::vector<std::pair<double, double>> F_trace;
};

// As qsmf-filter runs it: sentinels are refused (held); the filter starts at the first sample it
// accepts, at rest; the output is 0 before that.
AutoRun run_auto(const qsmf::sim::Trace& tr, const std::vector<double>& sentinels, double F0,
                 double F_min, double F_max, const AutoOptions& o) {
  AutoParams<double> p{{F0, auto_alpha, tr.T}, F_min, F_max};
  p.memory_s = o.memory_s;
  if (o.derivative) p.objective = AutoObjective::derivative;
  p.adapt_alpha = o.adapt_alpha;
  p.search = o.search;
  AutoFilter<double, K> f{p};
  if (f.status() != Status::ok)
    throw std::runtime_error(std::string("AutoFilter refused its parameters: ") +
                             to_string(f.status()));
  AutoRun r;
  r.x1.resize(tr.size());
  r.x2.resize(tr.size());
  r.F_trace.push_back({0.0, F0});
  bool started = false;
  for (size_t k = 0; k < tr.size(); ++k) {
    const double u = is_sentinel(tr.u[k], sentinels) ? nan : tr.u[k];
    if (!started && std::isfinite(u)) {
      f.reset(u);
      started = true;
    }
    const unsigned before = f.switches();
    if (started) f.step(u);
    if (f.switches() != before) r.F_trace.push_back({double(k) * tr.T, f.params().F});
    r.x1[k] = f.value();
    r.x2[k] = f.derivative();
  }
  r.switches = f.switches();
  return r;
}

std::vector<SampleClass> held(const qsmf::sim::Trace& tr, const std::vector<double>& sentinels) {
  std::vector<SampleClass> c(tr.size(), SampleClass::kept);
  for (size_t k = 0; k < tr.size(); ++k)
    if (is_sentinel(tr.u[k], sentinels)) c[k] = SampleClass::sentinel;
  return c;
}

double rmse(const std::vector<double>& y, const std::vector<double>& truth, size_t from,
            size_t to) {
  double s = 0;
  for (size_t k = from; k < to; ++k) s += (y[k] - truth[k]) * (y[k] - truth[k]);
  return std::sqrt(s / double(to - from));
}

// The tuner's range (and its choice), as qsmf-filter --F auto takes it; with `derivative`, the
// objective derivative's choice for qsmf's x2 (the velocity stage not searched).
Result offline(const qsmf::sim::Trace& tr, const std::vector<double>& sentinels,
               bool derivative = false) {
  Options opt;
  opt.sentinels = sentinels;
  if (derivative) {
    opt.objective = Objective::derivative;
    opt.velocity_stage = false;
  }
  return tune(tr.u, tr.T, opt);
}

// What is judged: x1 against the truth, or (objective derivative) x2 against its derivative.
const std::vector<double>& judged(const AutoRun& a, const AutoOptions& o) {
  return o.derivative ? a.x2 : a.x1;
}
const std::vector<double>& truth_of(const qsmf::sim::Trace& tr, const AutoOptions& o) {
  if (o.derivative && !tr.has_truth_d())
    throw std::logic_error("auto_validate: a recording without the truth's derivative");
  return o.derivative ? tr.truth_d : tr.truth;
}

// Where AutoFilter starts: at `start` of the way from F_min to F_max, on a log scale.
double start_F(const Result& off, const AutoOptions& o) {
  if (o.start < 0)
    return auto_start_F(off.diag.F_min, off.diag.F_max,
                        o.derivative ? AutoObjective::derivative : AutoObjective::value);
  const double F = off.diag.F_min * std::pow(off.diag.F_max / off.diag.F_min, o.start);
  return std::fmin(std::fmax(F, off.diag.F_min), off.diag.F_max);
}

}  // namespace

double ChangingRow::auto_worst() const {
  double w = 0;
  for (const Regime& g : regimes) w = std::fmax(w, g.auto_rmse / g.best_rmse);
  return w;
}
double ChangingRow::single_worst() const {
  double w = 0;
  for (const Regime& g : regimes) w = std::fmax(w, g.single_rmse / g.best_rmse);
  return w;
}

ChangingRow validate_changing(const ChangingRecording& r, const AutoOptions& o) {
  const auto& tr = r.trace;
  const size_t n = tr.size(), settle = size_t(std::ceil(o.settle * double(n)));
  ChangingRow row;
  row.cls = r.cls;
  row.seed = r.seed;
  row.T = tr.T;
  std::vector<size_t> starts{0};
  starts.insert(starts.end(), r.changes.begin(), r.changes.end());
  for (size_t i = 0; i < starts.size(); ++i) {
    Regime g;
    g.from = starts[i] + settle;
    g.to = i + 1 < starts.size() ? starts[i + 1] : n;
    if (g.from >= g.to) throw std::logic_error("auto_validate: a regime is shorter than settling");
    g.best_rmse = g.best_at_alpha = std::numeric_limits<double>::infinity();
    row.regimes.push_back(g);
  }
  const Result off = offline(tr, r.sentinels);
  row.start_F = start_F(off, o);
  const AutoRun a = run_auto(tr, r.sentinels, row.start_F, off.diag.F_min, off.diag.F_max, o);
  row.switches = a.switches;
  row.F_trace = a.F_trace;
  const std::vector<double>& truth = truth_of(tr, o);
  for (Regime& g : row.regimes) g.auto_rmse = rmse(judged(a, o), truth, g.from, g.to);

  // The fixed grid: c = F T^2 at 24 per decade from the truth's range R down to R / N^2, and
  // alpha in {1, 1.5, 2, 3, 4, 6}; each filter run over the whole recording as qsmf-filter runs
  // it, judged in each regime's window and over the whole recording after the first settling.
  double lo = tr.truth[0], hi = tr.truth[0];
  for (double x : tr.truth) lo = std::fmin(lo, x), hi = std::fmax(hi, x);
  const double R = hi - lo > 0 ? hi - lo : 1.0, T2 = tr.T * tr.T;
  const std::vector<SampleClass> cls = held(tr, r.sentinels);
  const int steps = int(std::ceil(24 * 2 * std::log10(double(n))));
  double best_whole = std::numeric_limits<double>::infinity();
  std::vector<double> single(row.regimes.size());
  for (double alpha : {1.0, 1.5, 2.0, 3.0, 4.0, 6.0})
    for (int s = 0; s <= steps; ++s) {
      const double F = R * std::pow(10.0, -double(s) / 24) / T2;
      if (check(Params<double>{F, alpha, tr.T}) != Status::ok) continue;
      std::vector<double> x2;
      std::vector<double> y = run_filter(tr.u, cls, tr.T, {F, alpha, true}, &x2);
      if (o.derivative) y = std::move(x2);
      const double whole = rmse(y, truth, settle, n);
      std::vector<double> per(row.regimes.size());
      for (size_t i = 0; i < row.regimes.size(); ++i) {
        Regime& g = row.regimes[i];
        per[i] = rmse(y, truth, g.from, g.to);
        if (per[i] < g.best_rmse) g.best_rmse = per[i], g.best_F = F, g.best_alpha = alpha;
        if (alpha == auto_alpha && per[i] < g.best_at_alpha)
          g.best_at_alpha = per[i], g.best_F_at_alpha = F;
      }
      if (whole < best_whole) {
        best_whole = whole;
        single = per;
        row.single_F = F;
        row.single_alpha = alpha;
      }
    }
  for (size_t i = 0; i < row.regimes.size(); ++i) row.regimes[i].single_rmse = single[i];
  return row;
}

StationaryRow validate_stationary(const Recording& r, const AutoOptions& o) {
  const auto& tr = r.trace;
  StationaryRow row;
  row.cls = r.cls->name;
  row.seed = r.seed;
  row.recommended = r.cls->recommended;
  row.seconds = double(tr.size()) * tr.T;
  const Result off = offline(tr, r.cls->sentinels, o.derivative);
  row.tuned_F = off.F;
  row.tuned_alpha = off.alpha;
  std::vector<SampleClass> cls(tr.size(), SampleClass::kept);
  if (off.hold_sentinels) cls = held(tr, r.cls->sentinels);
  std::vector<double> x2;
  std::vector<double> y = run_filter(tr.u, cls, tr.T, {off.F, off.alpha, off.hold_sentinels}, &x2);
  if (o.derivative) y = std::move(x2);
  const std::vector<double>& truth = truth_of(tr, o);
  AutoOptions own = o;
  if (o.memory_fraction > 0) own.memory_s = o.memory_fraction * row.seconds;
  row.memory_s = own.memory_s;
  const size_t n = tr.size();
  const size_t from = std::max<size_t>(size_t(std::ceil(0.1 * double(n))),
                                       size_t(std::ceil(3 * own.memory_s / tr.T)));
  row.from_s = double(from) * tr.T;
  row.tuned_rmse = rmse(y, truth, std::min(from, n - 1), n);
  const double centre = start_F(off, o);
  const AutoRun a = run_auto(tr, r.cls->sentinels, centre, off.diag.F_min, off.diag.F_max, own);
  row.auto_rmse = rmse(judged(a, own), truth, std::min(from, n - 1), n);
  row.switches = a.switches;
  row.auto_F = a.F_trace.back().second;

  // Convergence from 100 x too high and too low (within the range widened to hold the start):
  // the first time, on a 0.5 s grid, from which the rest of the recording is within 1.10.
  const size_t grid = std::max<size_t>(1, size_t(0.5 / tr.T));
  auto converge = [&](double F0) {
    const AutoRun s = run_auto(tr, r.cls->sentinels, F0, std::fmin(off.diag.F_min, F0),
                               std::fmax(off.diag.F_max, F0), own);
    double se_a = 0, se_t = 0, found = nan;
    // Backwards from the end: the suffix sums of both errors, checked at every grid point.
    for (size_t k = n; k-- > 0;) {
      const double e_a = judged(s, own)[k] - truth[k], e_t = y[k] - truth[k];
      se_a += e_a * e_a;
      se_t += e_t * e_t;
      if (k % grid == 0 && n - k >= 10 * grid) {
        if (se_a > 1.21 * se_t) break;  // not within from here: the last time that held stands
        found = double(k) * tr.T;
      }
    }
    return found;
  };
  row.converge_high_s = converge(off.F * 100);
  row.converge_low_s = converge(off.F / 100);
  return row;
}

}  // namespace qsmf::tune::validate
