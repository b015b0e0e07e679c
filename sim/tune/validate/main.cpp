// qsmf-tune-validate: the tuner against the truth on generated recordings (validate.hpp).
//   qsmf-tune-validate [--seeds N] [--first-seed S] [--class NAME[,NAME]] [--markdown]
//                      [--objective value|derivative|both|all] [--rows FILE.csv]
//                      [--write-recordings DIR] [--estimators | --velocity-estimators]
//                      [--check ...]
// Prints two tables, one row per class: the objective value (x1 against the x1 oracle, the
// prediction score, the old rule) and the objectives derivative and both (x2 against the x2
// oracle; both: x1 and x2 against theirs), then the summaries over the classes the README
// recommends qsmf for, against the targets of issues 10 and 20 (value: median x1/x1-oracle
// <= 1.05, worst <= 1.25; derivative: median x2/x2-oracle <= 1.05, worst <= 1.30). --check exits
// 1 unless the medians and worsts are within --max-median/--max-worst (value) and
// --max-median-d/--max-worst-d (derivative), default the targets. Deterministic: the recordings
// depend only on class and seed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "program.hpp"
#include "qsmf/sim/text.hpp"
#include "qsmf/tune/mask.hpp"
#include "recordings.hpp"
#include "validate.hpp"

namespace {

using namespace qsmf::tune::validate;

constexpr double target_median = 1.05, target_worst = 1.25;      // issue 10: the value
constexpr double target_median_d = 1.05, target_worst_d = 1.30;  // issue 20: the derivative

const char* const usage_text =
    "usage: qsmf-tune-validate [--seeds N] [--first-seed S] [--class NAME[,NAME]] [--markdown]\n"
    "                          [--objective value|derivative|both|all] [--rows FILE.csv]\n"
    "                          [--write-recordings DIR] [--json] [--samples N]\n"
    "                          [--estimators | --velocity-estimators]\n"
    "                          [--check [--max-median M] [--max-worst W] [--max-median-d M]\n"
    "                                   [--max-worst-d W] [--max-both B] [--max-velocity V]]\n"
    "       qsmf-tune-validate --help | --version\n"
    "qsmf::tune against the truth on generated recordings (docs/tuning.md): one row per class\n"
    "for the objective value (x1 / x1-oracle) and one for derivative and both (x2 / x2-oracle),\n"
    "then the summaries over the classes qsmf is recommended for. --check exits 1 unless, over\n"
    "those, the median x1 ratio <= --max-median (1.05), the worst <= --max-worst (1.25), the\n"
    "median x2 ratio of the objective derivative <= --max-median-d (1.05) and its worst <=\n"
    "--max-worst-d (1.30), and (with --max-both) the median of both's larger ratio over the\n"
    "best compromise's <= B (each for the objectives --objective runs). --estimators adds the\n"
    "velocity's estimators (qsmf's x2, the Kalman filter on the input, the velocity stage, each\n"
    "at its oracle and tuned, over the better of the x2 and Kalman oracles) and the value's\n"
    "comparators at their own best (median, Butterworth, 1-euro, Kalman); --velocity-estimators\n"
    "the first alone. With --max-velocity, --check also needs every class's median of the\n"
    "chosen velocity over the better oracle <= V.\n";

// One line, ending with the pointer to --help that the shared messages (qsmf::program) carry.
[[noreturn]] void usage(const std::string& why) {
  const char* const hint = " (see --help)";
  std::fprintf(stderr, "qsmf-tune-validate: %s%s\n", why.c_str(), why.ends_with(hint) ? "" : hint);
  std::exit(2);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double worst(const std::vector<double>& v) {
  double w = std::nan("");
  for (double x : v)
    if (std::isfinite(x)) w = std::isfinite(w) ? std::fmax(w, x) : x;
  return w;
}

std::string f3(double x) {
  if (!std::isfinite(x)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", x);
  return b;
}

// The recording as CSV, with the tuner's mask (kept: 1 where make_mask keeps the sample as a
// reading, with the class's sentinels), for prototypes of truth-free rules outside the tree.
void write_recording(const Recording& r, const std::string& dir) {
  const std::string base = dir + "/" + r.cls->name + "-" + std::to_string(r.seed);
  std::ofstream ini(base + ".ini");
  ini << r.scenario_text;
  std::ofstream csv(base + ".csv");
  qsmf::tune::Options o;
  o.sentinels = r.cls->sentinels;
  const qsmf::tune::Mask m = qsmf::tune::make_mask(r.trace.u, o);
  csv << "t,u,truth,truth_d,kept\n";
  for (size_t k = 0; k < r.trace.size(); ++k)
    csv << qsmf::sim::fmt(r.trace.t[k], 10) << "," << qsmf::sim::fmt(r.trace.u[k], 17) << ","
        << qsmf::sim::fmt(r.trace.truth[k], 17) << "," << qsmf::sim::fmt(r.trace.truth_d[k], 17)
        << "," << (m.cls[k] == qsmf::tune::SampleClass::kept ? 1 : 0) << "\n";
  if (!csv || !ini) throw std::runtime_error(base + ": cannot write");
}

// The ratios of one class (or of the recommended classes together).
struct Ratios {
  std::vector<double> value, prediction, old_rule, value_x2, derivative, prediction_d,
      derivative_x1, both1, both2, both_vs_oracle, oracle_both, held_gain;
  int held = 0, served = 0;
  std::vector<double> seconds, seconds_d, seconds_b;
  // --estimators: the derivative's estimators over the better of the qsmf-x2 and Kalman oracles
  // (issue 23), and the value's comparators at their best against qsmf at the tuner's choice.
  std::vector<double> d_x2_oracle, d_kalman_oracle, d_stage_oracle, d_x2_tuned, d_kalman_tuned,
      d_stage_tuned, d_chosen, v_qsmf_oracle, v_median, v_butterworth, v_one_euro, v_kalman,
      v_kalman_tuned, d_median, d_butterworth, d_one_euro, d_kalman, d_gated_tuned, d_ungated,
      d_gated_vs_chosen, d_gated_expected;
  int gated_chosen = 0;
  int stage_chosen = 0;
  void add_estimators(const Row& row) {
    const double b = row.best_x2_or_kalman(), q = row.tuned.rmse;
    d_x2_oracle.push_back(row.oracle2.rmse2 / b);
    d_kalman_oracle.push_back(row.oracle_kalman2.rmse2 / b);
    d_stage_oracle.push_back(row.oracle_stage.rmse2 / b);
    d_x2_tuned.push_back(row.tuned_d.rmse2 / b);
    d_kalman_tuned.push_back(row.kalman_tuned.rmse2 / b);
    d_stage_tuned.push_back(row.tuned_stage.rmse2 / b);
    d_chosen.push_back(row.tuned_velocity.rmse2 / b);
    d_gated_tuned.push_back(row.tuned_gated.rmse2 / b);
    d_ungated.push_back(row.tuned_ungated.rmse2 / b);
    d_gated_vs_chosen.push_back(row.tuned_gated.rmse2 / row.tuned_ungated.rmse2);
    d_gated_expected.push_back(row.gated_expected / row.tuned_gated.rmse2);
    gated_chosen += row.gated_chosen ? 1 : 0;
    stage_chosen += row.stage_chosen ? 1 : 0;
    v_qsmf_oracle.push_back(row.oracle.rmse / q);
    v_median.push_back(row.oracle_median / q);
    v_butterworth.push_back(row.oracle_butterworth / q);
    v_one_euro.push_back(row.oracle_one_euro / q);
    v_kalman.push_back(row.oracle_kalman1.rmse / q);
    v_kalman_tuned.push_back(row.kalman_tuned.rmse / q);
    // The derivative's comparators at their own best over the chosen velocity.
    const double c = row.tuned_velocity.rmse2;
    d_median.push_back(row.oracle_median2 / c);
    d_butterworth.push_back(row.oracle_butterworth2 / c);
    d_one_euro.push_back(row.oracle_one_euro2 / c);
    d_kalman.push_back(row.oracle_kalman2.rmse2 / c);
  }
  void add(const Row& row, bool sentinels) {
    if (std::isfinite(row.oracle_stage.rmse2)) add_estimators(row);
    value.push_back(row.ratio());
    prediction.push_back(row.predicted.rmse / row.oracle.rmse);
    old_rule.push_back(row.old_rule.rmse / row.oracle.rmse);
    value_x2.push_back(row.ratio_value_x2());
    derivative.push_back(row.ratio_d());
    prediction_d.push_back(row.predicted_d.rmse2 / row.oracle2.rmse2);
    derivative_x1.push_back(row.tuned_d.rmse / row.oracle.rmse);
    both1.push_back(row.ratio_b1());
    both2.push_back(row.ratio_b2());
    both_vs_oracle.push_back(row.ratio_b());
    oracle_both.push_back(row.oracle_both);
    held += row.tuned.hold ? 1 : 0;
    served += row.both_served ? 1 : 0;
    // What holding the sentinels buys at the best tuning: the oracle over both ways against
    // the oracle with the sentinels filtered as values.
    if (sentinels) held_gain.push_back(row.oracle.rmse / row.oracle_raw.rmse);
    seconds.push_back(row.tune_seconds);
    seconds_d.push_back(row.tune_seconds_d);
    seconds_b.push_back(row.tune_seconds_b);
  }
};

// N samples of a recording around its fastest motion (the truth's largest |derivative|): a short
// recording of the motion the filter must follow (--samples).
Recording middle_of(const Recording& r, size_t n) {
  Recording m = r;
  const auto& tr = r.trace;
  if (n >= tr.size()) return m;
  size_t at = 0;
  for (size_t k = 0; k < tr.size(); ++k)
    if (std::fabs(tr.truth_d[k]) > std::fabs(tr.truth_d[at])) at = k;
  const size_t b = std::min(tr.size() - n, at > n / 2 ? at - n / 2 : 0);
  auto cut = [&](const std::vector<double>& v) {
    return v.size() == tr.size() ? std::vector<double>(v.begin() + std::ptrdiff_t(b),
                                                       v.begin() + std::ptrdiff_t(b + n))
                                 : v;
  };
  m.trace.t = cut(tr.t);
  m.trace.u = cut(tr.u);
  m.trace.truth = cut(tr.truth);
  m.trace.truth_d = cut(tr.truth_d);
  m.trace.truth_dd = cut(tr.truth_dd);
  m.trace.raw.clear();
  return m;
}

std::string mw(const std::vector<double>& v) { return f3(median(v)) + " | " + f3(worst(v)); }

void write_row(std::ofstream& rows, const Row& row) {
  std::string w;
  for (const auto& x : row.warnings) w += (w.empty() ? "" : " | ") + x;
  for (char& ch : w)
    if (ch == '"') ch = '\'';
  using qsmf::sim::fmt;
  auto setting = [&](const Setting& s) {
    rows << fmt(s.F, 6) << "," << s.alpha << "," << s.hold << "," << fmt(s.rmse, 6) << ","
         << fmt(s.rmse2, 6) << ",";
  };
  rows << row.cls << "," << row.seed << "," << row.recommended << "," << row.samples << "," << row.T
       << ",";
  for (const Setting* s : {&row.tuned, &row.tuned_d, &row.tuned_b, &row.oracle, &row.oracle2})
    setting(*s);
  rows << fmt(row.oracle_raw.rmse, 6) << "," << fmt(row.predicted.rmse, 6) << ","
       << fmt(row.predicted_d.rmse2, 6) << "," << fmt(row.old_rule.F, 6) << ","
       << fmt(row.old_rule.rmse, 6) << "," << fmt(row.ratio(), 5) << "," << fmt(row.ratio_d(), 5)
       << "," << fmt(row.ratio_b1(), 5) << "," << fmt(row.ratio_b2(), 5) << ","
       << fmt(row.ratio_value_x2(), 5) << "," << fmt(row.oracle_both, 5) << "," << row.both_served
       << "," << fmt(row.expected_rmse, 6) << "," << fmt(row.expected_rmse2, 6) << ","
       << fmt(row.tune_seconds, 4) << "," << fmt(row.tune_seconds_d, 4) << ","
       << fmt(row.tune_seconds_b, 4) << "," << row.stage_chosen << ","
       << fmt(row.tuned_velocity.rmse2, 6) << "," << fmt(row.tuned_stage.F, 6) << ","
       << row.tuned_stage.alpha << "," << fmt(row.stage_ratio, 6) << ","
       << fmt(row.tuned_stage.rmse2, 6) << "," << fmt(row.kalman_ratio, 6) << ","
       << fmt(row.kalman_tuned.rmse, 6) << "," << fmt(row.kalman_tuned.rmse2, 6) << ","
       << fmt(row.oracle_stage.F, 6) << "," << row.oracle_stage.alpha << ","
       << fmt(row.oracle_stage.ratio, 6) << "," << fmt(row.oracle_stage.rmse2, 6) << ","
       << fmt(row.oracle_kalman1.rmse, 6) << "," << fmt(row.oracle_kalman2.rmse2, 6) << ","
       << fmt(row.oracle_median, 6) << "," << fmt(row.oracle_butterworth, 6) << ","
       << fmt(row.oracle_one_euro, 6) << "," << fmt(row.tuned_gated.F, 6) << ","
       << row.tuned_gated.alpha << "," << fmt(row.tuned_gated.ratio, 6) << ","
       << fmt(row.gated_gate, 6) << "," << fmt(row.tuned_gated.rmse2, 6) << ","
       << fmt(row.gated_expected, 6) << "," << row.gated_chosen << ",\"" << w << "\"\n";
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 12;
  uint64_t first = 1;
  std::vector<std::string> names;
  bool markdown = false, check = false, json = false;
  double max_velocity = 0;  // --max-velocity V: every class's median chosen / best <= V
  double max_median = target_median, max_worst = target_worst;
  double max_median_d = target_median_d, max_worst_d = target_worst_d;
  double max_both = 0;  // 0: not checked
  std::string rows_path, rec_dir;
  Which which;
  // --estimators: issue 23's velocity estimators and issue 20's comparators; --velocity-estimators:
  // the velocity's alone (the ctest's subset).
  bool estimators = false, comparators = false;
  size_t window = 0;  // --samples N: N samples from the middle of each recording
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(qsmf::program::missing_value(a));
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(usage_text, stdout);
      return 0;
    } else if (a == "--version") {
      return qsmf::program::print_version("qsmf-tune-validate");
    } else if (a == "--seeds")
      seeds = std::atoi(value().c_str());
    else if (a == "--first-seed")
      first = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--class")
      for (const auto& n : qsmf::sim::split(value(), ",")) names.push_back(n);
    else if (a == "--objective") {
      const std::string v = value();
      if (v == "all")
        which = Which{};
      else if (v == "value" || v == "derivative" || v == "both")
        which = Which{v == "value", v == "derivative", v == "both", v != "both"};
      else
        usage("--objective: '" + v + "' is not value, derivative, both or all");
    } else if (a == "--markdown")
      markdown = true;
    else if (a == "--check")
      check = true;
    else if (a == "--json")
      json = true;
    else if (a == "--max-median")
      max_median = std::atof(value().c_str());
    else if (a == "--max-worst")
      max_worst = std::atof(value().c_str());
    else if (a == "--max-median-d")
      max_median_d = std::atof(value().c_str());
    else if (a == "--max-worst-d")
      max_worst_d = std::atof(value().c_str());
    else if (a == "--estimators")
      estimators = comparators = true;
    else if (a == "--velocity-estimators")
      estimators = true;
    else if (a == "--max-velocity")
      max_velocity = std::atof(value().c_str());
    else if (a == "--max-both")
      max_both = std::atof(value().c_str());
    else if (a == "--rows")
      rows_path = value();
    else if (a == "--samples")  // N samples around the fastest motion
      window = size_t(std::atoll(value().c_str()));
    else if (a == "--write-recordings")
      rec_dir = value();
    else
      usage(qsmf::program::unknown_option(a));
  }
  if (seeds < 1) usage("--seeds must be >= 1");
  which.estimators = estimators;
  which.comparators = comparators;
  std::vector<const RecordingClass*> cls;
  if (names.empty())
    for (const auto& c : classes()) cls.push_back(&c);
  for (const auto& n : names) {
    const RecordingClass* c = find_class(n);
    if (!c) usage("no class '" + n + "'");
    cls.push_back(c);
  }
  if (!rec_dir.empty()) std::filesystem::create_directories(rec_dir);

  std::ofstream rows;
  if (!rows_path.empty()) {
    rows.open(rows_path);
    rows << "class,seed,recommended,samples,T";
    for (const char* s : {"tuned", "tuned_d", "tuned_b", "oracle", "oracle2"})
      for (const char* f : {"F", "alpha", "hold", "rmse", "rmse2"}) rows << "," << s << "_" << f;
    rows << ",oracle_raw_rmse,prediction_rmse,prediction_d_rmse2,old_rule_F,old_rule_rmse,ratio,"
            "ratio_d,ratio_b1,"
            "ratio_b2,ratio_value_x2,oracle_both,both_served,expected_rmse,expected_rmse2,tune_"
            "seconds,"
            "tune_seconds_d,tune_seconds_b,stage_chosen,velocity_rmse2,stage_F,stage_alpha,"
            "stage_ratio,stage_rmse2,kalman_ratio,kalman_rmse,kalman_rmse2,oracle_stage_F,"
            "oracle_stage_alpha,oracle_stage_ratio,oracle_stage_rmse2,oracle_kalman_rmse,"
            "oracle_kalman_rmse2,oracle_median_rmse,oracle_butterworth_rmse,oracle_one_euro_rmse,"
            "gated_F,gated_alpha,gated_ratio,gated_gate,gated_rmse2,gated_expected_rmse2,"
            "gated_chosen,warnings\n";
  }
  Ratios rec;  // the recommended classes
  std::vector<std::string> table1, table2, table3, table4, table5, table6;
  table6.push_back(
      "| class | qsmf recommended | recordings | x2 or stage (tuned) | gated tuned | worst | "
      "gated / x2 or stage | worst | score's expected / true | chosen of the three | worst | "
      "gated chosen |");
  table6.push_back("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
  table3.push_back(
      "| class | qsmf recommended | recordings | qsmf x2 oracle | Kalman oracle | stage oracle | "
      "qsmf x2 tuned | Kalman tuned | stage tuned | chosen (tuned) | worst | stage chosen |");
  table3.push_back("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
  table4.push_back(
      "| class | qsmf recommended | recordings | qsmf oracle | median best | Butterworth best | "
      "1-euro best | Kalman best | Kalman tuned |");
  table4.push_back("|---|---|---:|---:|---:|---:|---:|---:|---:|");
  table5.push_back(
      "| class | qsmf recommended | recordings | median best | Butterworth best | 1-euro best | "
      "Kalman best |");
  table5.push_back("|---|---|---:|---:|---:|---:|---:|");
  bool velocity_ok = true;
  std::string velocity_misses;
  if (markdown) {
    table1.push_back(
        "| class | qsmf recommended | recordings | tuned / oracle median | worst | prediction "
        "score median | worst | old rule median | worst | sentinels held | best held / best as "
        "values |");
    table1.push_back("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    table2.push_back(
        "| class | qsmf recommended | recordings | derivative: x2 / x2-oracle median | worst | "
        "30-step prediction score median | worst | its x1 / x1-oracle median | value's choice: x2 "
        "/ x2-oracle median | worst | both: x1 / "
        "x1-oracle median | worst | x2 / x2-oracle median | worst | best compromise median | "
        "both / best compromise median | worst | one choice serves both |");
    table2.push_back(
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:"
        "|");
  } else {
    char b[256];
    std::snprintf(b, sizeof b, "%-17s %-4s %4s  %-15s %-15s %-15s %-6s %s", "class", "rec", "n",
                  "tuned/oracle", "prediction", "old rule", "held", "held/raw");
    table1.push_back(b);
    std::snprintf(b, sizeof b, "%-17s %-4s %4s  %-15s %-15s %-7s %-15s %-15s %-15s %-7s %-15s %s",
                  "", "", "", "derivative x2", "30-step pred.", "its x1", "value's x2", "both x1",
                  "both x2", "best", "both/best", "served");
    table2.push_back(b);
  }
  for (const RecordingClass* c : cls) {
    Ratios r;
    for (int s = 0; s < seeds; ++s) {
      Recording recd = make_recording(*c, first + uint64_t(s));
      if (window > 0) recd = middle_of(recd, window);
      if (!rec_dir.empty()) write_recording(recd, rec_dir);
      const Row row = validate(recd, which);
      if (json)
        std::fprintf(stderr, "%s-%llu: %s", c->name.c_str(), (unsigned long long)recd.seed,
                     row.tuned_json.c_str());
      r.add(row, !c->sentinels.empty());
      if (row.recommended) rec.add(row, !c->sentinels.empty());
      if (rows) write_row(rows, row);
    }
    char b[768];
    const std::string held_s =
        c->sentinels.empty() ? "-" : std::to_string(r.held) + "/" + std::to_string(seeds);
    const std::string gain_s = c->sentinels.empty() ? "-" : f3(median(r.held_gain));
    const std::string served_s = std::to_string(r.served) + "/" + std::to_string(seeds);
    const char* yes = c->recommended ? "yes" : "no";
    if (markdown) {
      std::snprintf(b, sizeof b, "| %s | %s | %d | %s | %s | %s | %s | %s |", c->name.c_str(), yes,
                    seeds, mw(r.value).c_str(), mw(r.prediction).c_str(), mw(r.old_rule).c_str(),
                    held_s.c_str(), gain_s.c_str());
      table1.push_back(b);
      std::snprintf(b, sizeof b, "| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |",
                    c->name.c_str(), yes, seeds, mw(r.derivative).c_str(),
                    mw(r.prediction_d).c_str(), f3(median(r.derivative_x1)).c_str(),
                    mw(r.value_x2).c_str(), mw(r.both1).c_str(), mw(r.both2).c_str(),
                    f3(median(r.oracle_both)).c_str(), mw(r.both_vs_oracle).c_str(),
                    served_s.c_str());
      table2.push_back(b);
    } else {
      std::snprintf(b, sizeof b, "%-17s %-4s %4d  %-7s %-7s %-7s %-7s %-7s %-7s %-6s %s",
                    c->name.c_str(), yes, seeds, f3(median(r.value)).c_str(),
                    f3(worst(r.value)).c_str(), f3(median(r.prediction)).c_str(),
                    f3(worst(r.prediction)).c_str(), f3(median(r.old_rule)).c_str(),
                    f3(worst(r.old_rule)).c_str(), held_s.c_str(), gain_s.c_str());
      table1.push_back(b);
      std::snprintf(b, sizeof b,
                    "%-17s %-4s %4d  %-7s %-7s %-7s %-7s %-7s %-7s %-7s %-7s %-7s %-7s %-7s %-7s "
                    "%-7s %-7s %s",
                    c->name.c_str(), yes, seeds, f3(median(r.derivative)).c_str(),
                    f3(worst(r.derivative)).c_str(), f3(median(r.prediction_d)).c_str(),
                    f3(worst(r.prediction_d)).c_str(), f3(median(r.derivative_x1)).c_str(),
                    f3(median(r.value_x2)).c_str(), f3(worst(r.value_x2)).c_str(),
                    f3(median(r.both1)).c_str(), f3(worst(r.both1)).c_str(),
                    f3(median(r.both2)).c_str(), f3(worst(r.both2)).c_str(),
                    f3(median(r.oracle_both)).c_str(), f3(median(r.both_vs_oracle)).c_str(),
                    f3(worst(r.both_vs_oracle)).c_str(), served_s.c_str());
      table2.push_back(b);
    }
    if (estimators) {
      char e[512];
      const std::string chosen_s = std::to_string(r.stage_chosen) + "/" + std::to_string(seeds);
      std::snprintf(e, sizeof e, "| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |",
                    c->name.c_str(), yes, seeds, f3(median(r.d_x2_oracle)).c_str(),
                    f3(median(r.d_kalman_oracle)).c_str(), f3(median(r.d_stage_oracle)).c_str(),
                    f3(median(r.d_x2_tuned)).c_str(), f3(median(r.d_kalman_tuned)).c_str(),
                    f3(median(r.d_stage_tuned)).c_str(), f3(median(r.d_chosen)).c_str(),
                    f3(worst(r.d_chosen)).c_str(), chosen_s.c_str());
      table3.push_back(e);
      std::snprintf(e, sizeof e, "| %s | %s | %d | %s | %s | %s | %s | %s | %s |", c->name.c_str(),
                    yes, seeds, f3(median(r.v_qsmf_oracle)).c_str(), f3(median(r.v_median)).c_str(),
                    f3(median(r.v_butterworth)).c_str(), f3(median(r.v_one_euro)).c_str(),
                    f3(median(r.v_kalman)).c_str(), f3(median(r.v_kalman_tuned)).c_str());
      table4.push_back(e);
      std::snprintf(e, sizeof e, "| %s | %s | %d | %s | %s | %s | %s |", c->name.c_str(), yes,
                    seeds, f3(median(r.d_median)).c_str(), f3(median(r.d_butterworth)).c_str(),
                    f3(median(r.d_one_euro)).c_str(), f3(median(r.d_kalman)).c_str());
      table5.push_back(e);
      const std::string gated_s = std::to_string(r.gated_chosen) + "/" + std::to_string(seeds);
      std::snprintf(e, sizeof e, "| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |",
                    c->name.c_str(), yes, seeds, f3(median(r.d_ungated)).c_str(),
                    f3(median(r.d_gated_tuned)).c_str(), f3(worst(r.d_gated_tuned)).c_str(),
                    f3(median(r.d_gated_vs_chosen)).c_str(), f3(worst(r.d_gated_vs_chosen)).c_str(),
                    f3(median(r.d_gated_expected)).c_str(), f3(median(r.d_chosen)).c_str(),
                    f3(worst(r.d_chosen)).c_str(), gated_s.c_str());
      table6.push_back(e);
      if (max_velocity > 0 && !(median(r.d_chosen) <= max_velocity)) {
        velocity_ok = false;
        velocity_misses += " " + c->name + " " + f3(median(r.d_chosen));
      }
    }
    std::fprintf(stderr, "%s done\n", c->name.c_str());
  }
  if (which.value) {
    for (const auto& l : table1) std::printf("%s\n", l.c_str());
    std::printf("\n");
  }
  if (which.derivative || which.both) {
    for (const auto& l : table2) std::printf("%s\n", l.c_str());
    std::printf("\n");
  }
  if (estimators) {
    std::printf(
        "The derivative's estimators (x2 RMSE over the better of the qsmf-x2 oracle and the Kalman "
        "oracle, median per class; chosen: qsmf-tune --objective derivative's velocity):\n\n");
    for (const auto& l : table3) std::printf("%s\n", l.c_str());
    if (comparators) {
      std::printf(
          "\nThe value's comparators at their own best (x1 RMSE of each truth-seeing grid's best "
          "over qsmf's at qsmf-tune's choice, median per class; above 1: qsmf-tune's choice is "
          "better):\n\n");
      for (const auto& l : table4) std::printf("%s\n", l.c_str());
      std::printf(
          "\nThe derivative's comparators at their own best (x2 RMSE of each truth-seeing grid's "
          "best, the output's difference over T, and the Kalman filter's velocity, over the chosen "
          "velocity's, median per class; above 1: qsmf-tune's velocity is better):\n\n");
      for (const auto& l : table5) std::printf("%s\n", l.c_str());
    }
    std::printf(
        "\nThe gated stage (qsmf/gated_stage.hpp: the Kalman filter on the input where |u - x1| "
        "<= gate), tuned by the derivative's score (Options::gated_stage), x2 RMSE over the "
        "better of the two oracles and over the better of x2 and the stage, median per class; "
        "then the velocity chosen of the three:\n\n");
    for (const auto& l : table6) std::printf("%s\n", l.c_str());
    std::printf("\n");
  }
  std::vector<double> rec_old;
  for (double x : rec.old_rule)
    if (std::isfinite(x)) rec_old.push_back(x);
  const double med = median(rec.value), wst = worst(rec.value);
  const double med_d = median(rec.derivative), wst_d = worst(rec.derivative);
  const size_t n = rec.value.size();
  if (which.value) {
    std::printf(
        "recommended classes (%zu recordings), objective value: x1/x1-oracle median %s, worst %s "
        "(targets <= %.2f, <= %.2f); prediction score median %s, worst %s; old rule median %s, "
        "worst %s; x2/x2-oracle at the value's choice median %s, worst %s\n",
        n, f3(med).c_str(), f3(wst).c_str(), target_median, target_worst,
        f3(median(rec.prediction)).c_str(), f3(worst(rec.prediction)).c_str(),
        f3(median(rec_old)).c_str(), f3(worst(rec_old)).c_str(), f3(median(rec.value_x2)).c_str(),
        f3(worst(rec.value_x2)).c_str());
    std::printf("issue 10's targets: median %s, worst %s\n",
                med <= target_median ? "met" : "MISSED", wst <= target_worst ? "met" : "MISSED");
  }
  if (which.derivative) {
    std::printf(
        "recommended classes (%zu recordings), objective derivative: x2/x2-oracle median %s, "
        "worst %s (targets <= %.2f, <= %.2f); 30-step prediction score median %s, worst %s; its "
        "x1/x1-oracle median %s\n",
        n, f3(med_d).c_str(), f3(wst_d).c_str(), target_median_d, target_worst_d,
        f3(median(rec.prediction_d)).c_str(), f3(worst(rec.prediction_d)).c_str(),
        f3(median(rec.derivative_x1)).c_str());
    std::printf("issue 20's targets: median %s, worst %s\n",
                med_d <= target_median_d ? "met" : "MISSED",
                wst_d <= target_worst_d ? "met" : "MISSED");
  }
  if (which.both)
    std::printf(
        "recommended classes (%zu recordings), objective both: x1/x1-oracle median %s, worst %s; "
        "x2/x2-oracle median %s, worst %s; the best compromise (truth-seeing) median %s; the "
        "choice's larger ratio over the best compromise's median %s, worst %s; one choice serves "
        "both (the tuner's own verdict) on %d\n",
        n, f3(median(rec.both1)).c_str(), f3(worst(rec.both1)).c_str(),
        f3(median(rec.both2)).c_str(), f3(worst(rec.both2)).c_str(),
        f3(median(rec.oracle_both)).c_str(), f3(median(rec.both_vs_oracle)).c_str(),
        f3(worst(rec.both_vs_oracle)).c_str(), rec.served);
  std::printf(
      "tuning time (wall, median per recording): value %.3f s, derivative %.3f s, both %.3f s\n",
      median(rec.seconds), median(rec.seconds_d), median(rec.seconds_b));
  if (check) {
    if (n == 0) {
      std::fprintf(stderr, "qsmf-tune-validate: --check needs at least one recommended class\n");
      return 1;
    }
    bool ok = true;
    if (which.value && (!(med <= max_median) || !(wst <= max_worst))) {
      std::fprintf(stderr,
                   "qsmf-tune-validate: FAILED: value: median %s (<= %.2f), worst %s (<= %.2f)\n",
                   f3(med).c_str(), max_median, f3(wst).c_str(), max_worst);
      ok = false;
    }
    if (which.derivative && (!(med_d <= max_median_d) || !(wst_d <= max_worst_d))) {
      std::fprintf(
          stderr,
          "qsmf-tune-validate: FAILED: derivative: median %s (<= %.2f), worst %s (<= %.2f)\n",
          f3(med_d).c_str(), max_median_d, f3(wst_d).c_str(), max_worst_d);
      ok = false;
    }
    if (which.both && max_both > 0 && !(median(rec.both_vs_oracle) <= max_both)) {
      std::fprintf(stderr,
                   "qsmf-tune-validate: FAILED: both: median ratio to the best compromise %s "
                   "(<= %.2f)\n",
                   f3(median(rec.both_vs_oracle)).c_str(), max_both);
      ok = false;
    }
    if (max_velocity > 0 && !velocity_ok) {
      std::fprintf(stderr,
                   "qsmf-tune-validate: FAILED: velocity: chosen / best oracle median above %.2f "
                   "on:%s\n",
                   max_velocity, velocity_misses.c_str());
      ok = false;
    }
    if (!ok) return 1;
    std::printf("check: passed\n");
  }
  return 0;
}
