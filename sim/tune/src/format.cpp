#include "qsmf/tune/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace qsmf::tune {
namespace {

std::string g(double x, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

std::string jnum(double x) { return std::isfinite(x) ? shortest(x) : "null"; }

std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += ch;
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

std::string jbool(bool b) { return b ? "true" : "false"; }

}  // namespace

std::string shortest(double x) {
  if (!std::isfinite(x)) return g(x, 17);
  // At least as many digits as the integer part has, so that 5800 is not written 5.8e+03.
  const int whole = x != 0 && std::fabs(x) >= 1 ? int(std::floor(std::log10(std::fabs(x)))) + 1 : 1;
  for (int d = std::min(whole, 17); d <= 17; ++d) {
    const std::string s = g(x, d);
    if (std::strtod(s.c_str(), nullptr) == x) return s;
  }
  return g(x, 17);
}

NodeKeys node_keys(const Result& r) {
  const VelocityChoice& v = r.velocity;
  const bool gated = v.chosen && v.gated_chosen;
  const bool stage = v.chosen && v.stage && !gated;
  const double F = gated ? v.gated.F : stage ? v.F : r.F;
  const double alpha = gated ? v.gated.alpha : stage ? v.alpha : r.alpha;
  NodeKeys k{{{"F", shortest(F)}, {"alpha", shortest(alpha)}}, {}};
  if (v.chosen) k.set.push_back({"velocity", gated ? "gated" : stage ? "stage" : "x2"});
  if (gated) {
    k.set.push_back({"velocity_ratio", shortest(v.gated.ratio)});
    k.set.push_back({"velocity_gate", shortest(v.gated.gate)});
  } else if (stage) {
    k.set.push_back({"velocity_ratio", shortest(v.ratio)});
    k.drop.push_back("velocity_gate");
  } else if (v.chosen) {
    k.drop.push_back("velocity_ratio");
    k.drop.push_back("velocity_gate");
  }
  return k;
}

std::vector<std::string> qsmf_filter_args(const Result& r) {
  const NodeKeys k = node_keys(r);
  std::vector<std::string> a{"--F",          k.set[0].value, "--alpha",
                             k.set[1].value, "--T",          shortest(r.T)};
  // The stage's keys as qsmf-filter's options: its ratio names which stage, the gate follows.
  const bool gated = k.set.size() > 2 && k.set[2].value == "gated";
  for (size_t i = 3; i < k.set.size(); ++i) {
    a.push_back(k.set[i].key == "velocity_gate" ? "--gate"
                : gated                         ? "--gated-stage"
                                                : "--velocity-stage");
    a.push_back(k.set[i].value);
  }
  return a;
}

std::string setting_json(const Pick& s, bool sentinels) {
  std::string o = "{\"F\": " + jnum(s.F) + ", \"alpha\": " + jnum(s.alpha);
  if (sentinels) o += ", \"hold_sentinels\": " + jbool(s.hold_sentinels);
  return o + ", \"expected_rmse\": " + jnum(s.expected_rmse_x1) +
         ", \"expected_rmse_x2\": " + jnum(s.expected_rmse_x2) + "}";
}

// The gated stage's best ("gated": ratio 0 where it was not searched).
std::string gated_json(const VelocityChoice& v) {
  if (v.gated.ratio <= 0) return "";
  return ", \"gated\": {\"F\": " + jnum(v.gated.F) + ", \"alpha\": " + jnum(v.gated.alpha) +
         ", \"ratio\": " + jnum(v.gated.ratio) + ", \"gate\": " + jnum(v.gated.gate) +
         ", \"expected_rmse_x2\": " + jnum(v.gated.expected_rmse) + "}";
}

std::string to_json(const Result& r) {
  const Diagnostics& d = r.diag;
  std::string o =
      "{\"F\": " + jnum(r.F) + ", \"alpha\": " + jnum(r.alpha) + ", \"T\": " + jnum(r.T);
  if (r.sentinels_given) o += ", \"hold_sentinels\": " + jbool(r.hold_sentinels);
  o += ", \"objective\": " + jstr(to_string(r.objective));
  o += ", \"expected_rmse\": " + jnum(d.expected_rmse);
  o += ", \"expected_rmse_x2\": " + jnum(d.expected_rmse_x2);
  o += ", \"expected_lag_s\": " + jnum(d.expected_lag_s);
  if (r.objective == Objective::both)
    o += ", \"both\": {\"served\": " + jbool(r.both.served) +
         ", \"x1_ratio\": " + jnum(r.both.x1_ratio) + ", \"x2_ratio\": " + jnum(r.both.x2_ratio) +
         ", \"value\": " + setting_json(r.both.value, r.sentinels_given) +
         ", \"derivative\": " + setting_json(r.both.derivative, r.sentinels_given) + "}";
  if (r.timing) {
    const Timing& t = *r.timing;
    o += ", \"timestamps\": {\"T_is_median\": " + jbool(t.T_is_median) +
         ", \"intervals\": " + std::to_string(t.intervals) + ", \"median\": " + jnum(t.median) +
         ", \"p05\": " + jnum(t.p05) + ", \"p95\": " + jnum(t.p95) + ", \"max\": " + jnum(t.max) +
         ", \"jitter\": " + jnum(t.jitter) + ", \"gaps\": " + std::to_string(t.gaps) +
         ", \"held\": " + std::to_string(t.held) + "}";
  }
  if (r.velocity.chosen)
    o += ", \"velocity\": {\"estimator\": " +
         jstr(r.velocity.gated_chosen ? "gated"
              : r.velocity.stage      ? "stage"
                                      : "x2") +
         ", \"stage\": {\"F\": " + jnum(r.velocity.F) + ", \"alpha\": " + jnum(r.velocity.alpha) +
         ", \"ratio\": " + jnum(r.velocity.ratio) +
         ", \"tracking_index\": " + jnum(r.velocity.tracking_index) +
         ", \"expected_rmse\": " + jnum(r.velocity.expected_rmse_x1) +
         ", \"expected_rmse_x2\": " + jnum(r.velocity.expected_rmse) +
         "}, \"x2\": {\"F\": " + jnum(r.F) + ", \"alpha\": " + jnum(r.alpha) +
         ", \"expected_rmse_x2\": " + jnum(d.expected_rmse_x2) + "}" + gated_json(r.velocity) + "}";
  o += ", \"qsmf_filter_args\": [";
  const std::vector<std::string> args = qsmf_filter_args(r);
  for (size_t i = 0; i < args.size(); ++i) o += (i ? ", " : "") + jstr(args[i]);
  o += "]";
  o += ", \"diagnostics\": {";
  auto field = [&](const char* k, const std::string& v, bool first = false) {
    if (!first) o += ", ";
    o += jstr(k) + ": " + v;
  };
  auto count = [](size_t n) { return std::to_string(n); };
  field("samples", count(d.samples), true);
  field("nonfinite", count(d.nonfinite));
  field("sentinel", count(d.sentinel));
  field("out_of_range", count(d.out_of_range));
  field("impulses", count(d.impulses));
  field("scored", count(d.scored));
  field("impulse_fraction", jnum(d.impulse_fraction));
  field("sentinel_fraction", jnum(d.sentinel_fraction));
  field("longest_burst", count(d.longest_burst));
  field("longest_burst_s", jnum(d.longest_burst_s));
  field("hampel_half_window", count(d.hampel_half_window));
  field("noise_sigma", jnum(d.noise_sigma));
  field("noise_rho1", jnum(d.noise_rho1));
  field("noise_correlated", jbool(d.noise_correlated));
  field("residual_rho1", jnum(d.residual_rho1));
  field("residual_rho2", jnum(d.residual_rho2));
  field("residual_rho3", jnum(d.residual_rho3));
  field("residual_white", jbool(d.residual_white));
  field("expected_lag_s", jnum(d.expected_lag_s));
  if (r.sentinels_given) {
    field("expected_rmse_raw", jnum(d.expected_rmse_raw));
    field("expected_rmse_held", jnum(d.expected_rmse_held));
  }
  field("signal_range", jnum(d.signal_range));
  field("quantisation_step", jnum(d.quantisation_step));
  field("lattice_score", jbool(d.lattice_score));
  field("value_window", count(d.value_window));
  field("derivative_window", count(d.derivative_window));
  field("reference_rmse", jnum(d.reference_rmse));
  field("steps", count(d.steps));
  field("F_min", jnum(d.F_min));
  field("F_max", jnum(d.F_max));
  field("candidates", count(d.candidates));
  o += "}, \"warnings\": [";
  for (size_t i = 0; i < r.warnings.size(); ++i) o += (i ? ", " : "") + jstr(r.warnings[i]);
  return o + "]}\n";
}

std::string to_ini(const Result& r) {
  const Diagnostics& d = r.diag;
  std::string o = std::string("# qsmf-tune, objective ") + to_string(r.objective) +
                  ": expected rmse x1 " + g(d.expected_rmse, 3) + ", x2 " +
                  g(d.expected_rmse_x2, 3) + " /s, noise sigma " + g(d.noise_sigma, 3) + ", lag " +
                  g(d.expected_lag_s, 3) + " s\n";
  if (r.objective == Objective::both) {
    o += "# " + both_verdict(r) + "\n";
    if (!r.both.served)
      for (const auto& [name, s] :
           {std::pair{"value", &r.both.value}, std::pair{"derivative", &r.both.derivative}})
        o += std::string("# the ") + name + "'s own choice: F = " + shortest(s->F) +
             ", alpha = " + shortest(s->alpha) + " (x1 " + g(s->expected_rmse_x1, 3) + ", x2 " +
             g(s->expected_rmse_x2, 3) + " /s)\n";
  }
  if (r.sentinels_given && r.hold_sentinels)
    o += "# hold the sentinel samples: no_echo = no-sample (an ultrasonic channel)\n";
  // The node's keys (node_keys): a stage's own F and alpha, x2's choice in a comment.
  const NodeKeys k = node_keys(r);
  const std::string velocity = k.set.size() > 2 ? k.set[2].value : "x2";
  if (velocity != "x2")
    o += std::string("# the ") + (velocity == "gated" ? "gated" : "velocity") +
         " stage (qsmf's x2 alone: F = " + shortest(r.F) + ", alpha = " + shortest(r.alpha) + ")\n";
  for (const NodeKey& key : k.set) {
    o += key.key + " = " + key.value + "\n";
    if (key.key == "alpha") o += "T = " + shortest(r.T) + "\n";
  }
  return o;
}

std::string both_verdict(const Result& r) {
  const Both& b = r.both;
  const std::string ratios =
      "x1 " + g(b.x1_ratio, 3) + " and x2 " + g(b.x2_ratio, 3) + " times their own best";
  return b.served ? "one choice serves both: " + ratios
                  : "no single (F, alpha) serves both (" + ratios +
                        " at the best compromise): each output's own choice is given";
}

std::string to_text(const Result& r, const TextContext& ctx) {
  const std::vector<double>& sentinels = ctx.sentinels;
  const Diagnostics& d = r.diag;
  auto pct = [](double f) { return g(100 * f, 3) + " %"; };
  std::string o;
  o += "qsmf-tune: " + std::to_string(d.samples) + " samples, T = " + shortest(r.T) + " s\n";
  o += "choice     F = " + shortest(r.F) + " (input units/s^2), alpha = " + shortest(r.alpha);
  if (r.sentinels_given)
    o += r.hold_sentinels ? ", sentinels held" : ", sentinels filtered as values";
  o += "\n";
  o += std::string("objective  ") + to_string(r.objective) +
       (r.objective == Objective::value        ? " (the error of x1, the value)"
        : r.objective == Objective::derivative ? " (the error of x2, the derivative)"
                                               : " (x1 and x2 each close to its own best)") +
       "\n";
  o += "expected   rmse x1 " + g(d.expected_rmse, 3) + ", x2 " + g(d.expected_rmse_x2, 3) +
       " /s against the truth (the tuner's estimates), lag " + g(d.expected_lag_s * 1e3, 3) +
       " ms\n";
  if (r.objective == Objective::both) {
    o += "both       " + both_verdict(r) + "\n";
    for (const auto& [name, s] :
         {std::pair{"value", &r.both.value}, std::pair{"derivative", &r.both.derivative}})
      o += std::string("both       the ") + name + "'s own choice: F = " + shortest(s->F) +
           ", alpha = " + shortest(s->alpha) + " (expected rmse x1 " + g(s->expected_rmse_x1, 3) +
           ", x2 " + g(s->expected_rmse_x2, 3) + " /s)\n";
  }
  if (r.timing) {
    const Timing& t = *r.timing;
    o += "timestamps " + std::to_string(t.intervals) + " intervals, median " +
         g(t.median * 1e3, 4) + " ms (5-95 %: " + g(t.p05 * 1e3, 4) + "-" + g(t.p95 * 1e3, 4) +
         " ms, longest " + g(t.max * 1e3, 4) + " ms), jitter +-" + g(100 * t.jitter, 2) + " %; " +
         (t.T_is_median ? "tuned at T = the median" : "tuned at the given T") +
         (t.held ? "; " + std::to_string(t.held) + " periods held in " + std::to_string(t.gaps) +
                       " gaps"
                 : std::string()) +
         "\n";
  }
  o += "noise      sigma " + g(d.noise_sigma, 3) + ", lag-1 correlation " + g(d.noise_rho1, 2) +
       (d.noise_correlated ? " (correlated: corrected for)" : "") +
       "; residual autocorrelation at lags 1-3: " + g(d.residual_rho1, 2) + " " +
       g(d.residual_rho2, 2) + " " + g(d.residual_rho3, 2) +
       (d.residual_white ? " (white, or lag 1 corrected)" : " (correlated beyond lag 1)") + "\n";
  o += "masked     " + pct(d.impulse_fraction) + " impulses, " + pct(d.sentinel_fraction) +
       " sentinels, " + std::to_string(d.out_of_range) + " out of range, " +
       std::to_string(d.nonfinite) + " not finite; longest burst " +
       std::to_string(d.longest_burst) + (d.longest_burst == 1 ? " sample (" : " samples (") +
       g(d.longest_burst_s, 3) + " s)\n";
  if (r.sentinels_given)
    o += "sentinels  held: rmse " + g(d.expected_rmse_held, 3) +
         ", as values: " + g(d.expected_rmse_raw, 3) + " -> " +
         (r.hold_sentinels ? "hold them" : "filter them as values") + "\n";
  o += "searched   F in [" + g(d.F_min, 3) + ", " + g(d.F_max, 3) + "], " +
       std::to_string(d.candidates) + " candidates\n";
  if (r.velocity.chosen) {
    const VelocityChoice& v = r.velocity;
    const std::string stage = "the velocity stage (F = " + g(v.F, 4) +
                              ", alpha = " + g(v.alpha, 3) + ", a Kalman filter of ratio " +
                              g(v.ratio, 4) + " 1/s^2 on x1)";
    const std::string x2 = "qsmf's x2 (F = " + g(r.F, 4) + ", alpha = " + g(r.alpha, 3) + ")";
    if (v.gated_chosen)
      o += "velocity   the gated stage (F = " + g(v.gated.F, 4) +
           ", alpha = " + g(v.gated.alpha, 3) + ", a Kalman filter of ratio " +
           g(v.gated.ratio, 4) + " 1/s^2 on the samples within " + g(v.gated.gate, 4) +
           " of x1): expected rmse " + g(v.gated.expected_rmse, 3) + " against " +
           g(v.stage ? v.expected_rmse : d.expected_rmse_x2, 3) + " for " + (v.stage ? stage : x2) +
           "\n";
    else
      o += "velocity   " + (v.stage ? stage : x2) + ": expected rmse " +
           g(v.stage ? v.expected_rmse : d.expected_rmse_x2, 3) + " against " +
           g(v.stage ? d.expected_rmse_x2 : v.expected_rmse, 3) + " for " +
           (v.stage       ? x2
            : v.ratio > 0 ? stage
                          : std::string("the stage (none scored)")) +
           "\n";
  }
  std::string cmd =
      "qsmf-filter " + (ctx.filter_input.empty() ? std::string() : ctx.filter_input + " ");
  {
    const std::vector<std::string> args = qsmf_filter_args(r);
    for (size_t i = 0; i < args.size(); ++i) cmd += (i ? " " : "") + args[i];
  }
  if (!ctx.filter_reads_stdin) {
    if (r.sentinels_given && r.hold_sentinels && !sentinels.empty())
      cmd += "  (it filters the sentinel readings as values; the choice assumed them held)";
  } else if (r.sentinels_given && r.hold_sentinels && !sentinels.empty()) {
    std::string cond;
    for (size_t i = 0; i < sentinels.size(); ++i)
      cond += (i ? " || $1 == " : "$1 == ") + shortest(sentinels[i]);
    if (ctx.filter_input.empty())
      cmd = "awk '{ print (" + cond + ") ? \"nan\" : $1 }' RECORDING | " + cmd;
    else
      cmd += " < RECORDING  (with the sentinel readings replaced by nan)";
  } else {
    cmd += " < RECORDING";
  }
  if (ctx.filter_command) o += "command    " + cmd + "\n";
  for (const std::string& w : r.warnings) o += "warning    " + w + "\n";
  return o;
}

}  // namespace qsmf::tune
