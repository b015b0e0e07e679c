#include "qsmf/sim/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "qsmf/sim/text.hpp"
#include "qsmf/tune/tune.hpp"

namespace qsmf::sim {

const FilterResult* ScenarioResult::find(const std::string& filter) const {
  for (const auto& r : results)
    if (r.spec.name == filter) return &r;
  for (const auto& r : results)  // "median": median-N
    if (r.spec.name.rfind(filter + "-", 0) == 0) return &r;
  return nullptr;
}

uint32_t burst_rule_length(const Scenario& s) {
  uint64_t L = 0;
  auto scan = [&](const std::vector<NoiseModel>& v) {
    for (const auto& m : v)
      if (m.burst_kind() && m.p > 0) L = std::max<uint64_t>(L, m.len.quantile_len(0.95));
  };
  scan(s.noise);
  scan(s.input_noise);
  return uint32_t(L > 31 ? 31 : L);
}

std::vector<double> sentinels_of(const Scenario& s) {
  std::vector<double> v;
  auto add = [&](double x) {
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  };
  if (s.sensor == SensorKind::ultrasonic) add(s.no_echo == NoEcho::max ? s.range_max : 0.0);
  if (s.sensor != SensorKind::none) return v;  // an encoder has no "no reading" value
  for (const auto& m : s.noise)
    if (m.kind == NoiseKind::dropout && m.p > 0) {
      if (m.fill == Fill::zero) add(0.0);
      if (m.fill == Fill::max) add(s.range_max);
      if (m.fill == Fill::number) add(m.fill_value);
    }
  return v;
}

namespace {

ScenarioResult run_all(ScenarioResult r, TuneInput in) {
  const Trace& tr = r.trace;
  const size_t from = std::min(tr.size(), size_t(std::ceil(r.windows.settle / tr.T - 1e-9)));
  in.u = &tr.u;
  in.T = tr.T;
  in.eval_from = from;
  in.sentinels = r.sentinels;
  r.F = in.qsmf.F;
  r.alpha = in.qsmf.alpha;
  r.held = in.qsmf.held;
  r.reference = in.reference_name.empty() ? in.qsmf : in.reference;
  r.bank = make_bank(in);
  for (const FilterSpec& spec : r.bank.filters) {
    auto f = spec.make();
    FilterResult fr{spec, run_filter(*f, tr.u), {}};
    if (tr.has_truth()) {
      fr.m = score(fr.run.y, fr.run.dy, tr.truth,
                   tr.has_truth_d() ? tr.truth_d : std::vector<double>{}, r.windows);
    } else {
      const double nan = std::nan("");
      fr.m = {nan, nan, nan, nan, nan, nan, nan, nan, nan};
      fr.m.roughness = roughness(
          fr.run.y, std::min(fr.run.y.size(), size_t(std::ceil(r.windows.settle / tr.T - 1e-9))));
    }
    r.results.push_back(std::move(fr));
  }
  return r;
}

// The headline qsmf as qsmf::tune chooses it from the input (and the sensor's "no reading"
// values); how describes it for the table's header. `what` names the input in the message of a
// std::invalid_argument when it cannot be tuned.
QsmfChoice tuned_headline(const Trace& tr, const std::vector<double>& sentinels, double alpha,
                          const std::string& what, std::string& how) {
  qsmf::tune::Options o;
  o.sentinels = sentinels;
  if (alpha > 0) o.alphas = {alpha};
  try {
    const qsmf::tune::Result t = qsmf::tune::tune(tr.u, tr.T, o);
    how = "F = " + fmt(t.F, 4) + " (qsmf-tune, from the input alone), alpha = " + fmt(t.alpha, 3) +
          (t.hold_sentinels ? ", no-reading values held" : "");
    return {t.F, t.alpha, t.hold_sentinels ? sentinels : std::vector<double>{}};
  } catch (const qsmf::tune::Error& e) {
    throw std::invalid_argument(what + ", and the input cannot be tuned: " + e.what());
  }
}

// The comparators' own qsmf where the headline is tuned: F from the truth (a rule that reads
// it, hence the row's name), F = margin x max |truth''|, at the given alpha.
constexpr const char* truth_rule_row = "qsmf-truthF";
std::string truth_rule_text(double margin, double F, double alpha) {
  return std::string("; the comparators' ") + truth_rule_row + ": F = " + fmt(margin, 3) +
         " x max|d2 truth/dt2| = " + fmt(F, 4) + ", alpha = " + fmt(alpha, 3);
}

}  // namespace

ScenarioResult evaluate(Scenario& s) {
  ScenarioResult r;
  r.trace = build_trace(s);
  r.name = s.name;
  r.units = s.units;
  r.windows = {s.T, s.settle, s.max_lag, s.settle_band, 0.2, 0.0};
  r.zoom_t0 = s.zoom_t0;
  r.zoom_t1 = s.zoom_t1;
  r.sentinels = sentinels_of(s);
  TuneInput in{};
  if (s.F_fixed > 0) {  // the scenario's F: the headline's, and the comparators' too
    in.qsmf = {s.F_fixed, s.alpha, {}};
    in.tuned_row = true;
    r.F_rule = "F = " + fmt(s.F_fixed, 6) + " (scenario), alpha = " + fmt(s.alpha, 3);
  } else {
    in.qsmf = tuned_headline(r.trace, r.sentinels, 0, s.name + ": F = auto", r.F_rule);
    in.reference_name = truth_rule_row;
    in.reference = {s.F_auto, s.alpha, {}};
    r.F_rule += truth_rule_text(s.F_margin, s.F_auto, s.alpha);
  }
  in.longest_burst = burst_rule_length(s);
  return run_all(std::move(r), std::move(in));
}

ScenarioResult evaluate_trace(const std::string& name, Trace tr, double F, double alpha,
                              double settle, uint32_t longest_burst) {
  ScenarioResult r;
  r.name = name;
  TuneInput in{};
  in.longest_burst = longest_burst;
  if (F > 0) {
    in.qsmf = {F, alpha > 0 ? alpha : 4, {}};
    in.tuned_row = true;
    r.F_rule = "F = " + fmt(F, 6) + " (--F), alpha = " + fmt(in.qsmf.alpha, 3);
  } else {
    // No F: the tuner chooses from the input alone (alpha too, unless given). With a truth, the
    // comparators get their own qsmf at F = 10 x max|truth''| (alpha 4 unless given).
    in.qsmf = tuned_headline(tr, {}, alpha, "no --F", r.F_rule);
    if (tr.has_truth()) {
      double amax = 0;
      for (double a : tr.truth_dd)
        if (std::isfinite(a)) amax = std::fmax(amax, std::fabs(a));
      if (amax > 0) {
        in.reference_name = truth_rule_row;
        in.reference = {10 * amax, alpha > 0 ? alpha : 4, {}};
        r.F_rule += truth_rule_text(10, in.reference.F, in.reference.alpha);
      }
    }
  }
  r.windows = {tr.T, settle, 0.25, 0.05, 0.2, 0.0};
  r.trace = std::move(tr);
  return run_all(std::move(r), std::move(in));
}

std::string table_csv_header() {
  return "scenario,filter,tuning,rmse,max_err,lag_ms,overshoot_pct,settling_s,chatter_per_s,tv_"
         "rest,roughness,deriv_rmse,rejected\n";
}

std::string table_csv_rows(const ScenarioResult& r) {
  std::string out;
  for (const auto& fr : r.results) {
    const Metrics& m = fr.m;
    out += r.name + "," + fr.spec.name + "," + fr.spec.tuning + "," + fmt(m.rmse, 6) + "," +
           fmt(m.max_err, 6) + "," + fmt(m.lag * 1e3, 5) + "," + fmt(m.overshoot * 100, 4) + "," +
           fmt(m.settling, 5) + "," + fmt(m.chatter, 5) + "," + fmt(m.tv_rest, 5) + "," +
           fmt(m.roughness, 5) + "," + fmt(m.deriv_rmse, 6) + "," +
           std::to_string(fr.run.rejected) + "\n";
  }
  return out;
}

std::string table_text(const ScenarioResult& r) {
  std::string out = "== " + r.name + "  (" + r.F_rule + "; T = " + fmt(r.trace.T, 4) + " s, " +
                    std::to_string(r.trace.size()) +
                    " samples, scored from t = " + fmt(r.windows.settle, 4) + " s" +
                    (r.units.empty() ? "" : ", units " + r.units) + ")\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-11s %-24s %10s %10s %8s %8s %8s %8s %10s %9s %10s %6s\n",
                "filter", "tuning", "rmse", "max_err", "lag_ms", "over_%", "settle_s", "chat/s",
                "tv_rest", "rough", "d_rmse", "rej");
  out += buf;
  for (const auto& fr : r.results) {
    const Metrics& m = fr.m;
    std::snprintf(buf, sizeof buf,
                  "%-11s %-24s %10.4g %10.4g %8.3g %8.3g %8.3g %8.3g %10.4g %9.3g %10.4g %6llu\n",
                  fr.spec.name.c_str(), fr.spec.tuning.c_str(), m.rmse, m.max_err, m.lag * 1e3,
                  m.overshoot * 100, m.settling, m.chatter, m.tv_rest, m.roughness, m.deriv_rmse,
                  static_cast<unsigned long long>(fr.run.rejected));
    out += buf;
  }
  return out;
}

void write_trace_csv(const ScenarioResult& r, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write trace CSV");
  const Trace& tr = r.trace;
  f << "t,u,truth,truth_d";
  for (const auto& fr : r.results) f << ",y_" << fr.spec.name << ",dy_" << fr.spec.name;
  for (const auto& fr : r.results)  // the live F of a filter that chooses it (qsmf-auto)
    if (!fr.run.F.empty()) f << ",F_" << fr.spec.name;
  f << "\n";
  for (size_t k = 0; k < tr.size(); ++k) {
    f << fmt(tr.t[k], 10) << "," << fmt(tr.u[k], 10) << ","
      << (tr.has_truth() ? fmt(tr.truth[k], 10) : "") << ","
      << (tr.has_truth_d() ? fmt(tr.truth_d[k], 10) : "");
    for (const auto& fr : r.results)
      f << "," << fmt(fr.run.y[k], 10) << "," << fmt(fr.run.dy[k], 10);
    for (const auto& fr : r.results)
      if (!fr.run.F.empty()) f << "," << fmt(fr.run.F[k], 10);
    f << "\n";
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace qsmf::sim
