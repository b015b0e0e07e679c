// qsmf-tune-validate: the tuner against the truth on generated recordings (validate.hpp).
//   qsmf-tune-validate [--seeds N] [--first-seed S] [--class NAME[,NAME]] [--markdown]
//                      [--rows FILE.csv] [--write-recordings DIR] [--check]
// Prints one row per class (the tuned/oracle ratio's median and worst, the same for the
// prediction score and the old rule) and the summary over the classes the README recommends
// qsmf for, against the targets of issue 10 (median ratio <= 1.05, worst <= 1.25). --check exits
// 1 unless the median <= --max-median and the worst <= --max-worst (default: the targets).
// Deterministic: the recordings depend only on class and seed.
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
#include "recordings.hpp"
#include "validate.hpp"

namespace {

using namespace qsmf::tune::validate;

constexpr double target_median = 1.05, target_worst = 1.25;

const char* const usage_text =
    "usage: qsmf-tune-validate [--seeds N] [--first-seed S] [--class NAME[,NAME]] [--markdown]\n"
    "                          [--rows FILE.csv] [--write-recordings DIR] [--json]\n"
    "                          [--check [--max-median M] [--max-worst W]]\n"
    "       qsmf-tune-validate --help | --version\n"
    "qsmf::tune against the truth on generated recordings (docs/tuning.md): one row per class,\n"
    "then the summary over the classes qsmf is recommended for. --check exits 1 unless the\n"
    "median tuned/oracle ratio <= --max-median (1.05) and the worst <= --max-worst (1.25).\n";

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

void write_recording(const Recording& r, const std::string& dir) {
  const std::string base = dir + "/" + r.cls->name + "-" + std::to_string(r.seed);
  std::ofstream ini(base + ".ini");
  ini << r.scenario_text;
  std::ofstream csv(base + ".csv");
  csv << "t,u,truth\n";
  for (size_t k = 0; k < r.trace.size(); ++k)
    csv << qsmf::sim::fmt(r.trace.t[k], 10) << "," << qsmf::sim::fmt(r.trace.u[k], 17) << ","
        << qsmf::sim::fmt(r.trace.truth[k], 17) << "\n";
  if (!csv || !ini) throw std::runtime_error(base + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 12;
  uint64_t first = 1;
  std::vector<std::string> names;
  bool markdown = false, check = false, json = false;
  double max_median = target_median, max_worst = target_worst;
  std::string rows_path, rec_dir;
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
    else if (a == "--markdown")
      markdown = true;
    else if (a == "--check")
      check = true;
    else if (a == "--json")
      json = true;
    else if (a == "--max-median")
      max_median = std::atof(value().c_str());
    else if (a == "--max-worst")
      max_worst = std::atof(value().c_str());
    else if (a == "--rows")
      rows_path = value();
    else if (a == "--write-recordings")
      rec_dir = value();
    else
      usage(qsmf::program::unknown_option(a));
  }
  if (seeds < 1) usage("--seeds must be >= 1");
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
    rows
        << "class,seed,recommended,samples,T,tuned_F,tuned_alpha,tuned_hold,tuned_rmse,oracle_F,"
           "oracle_alpha,"
           "oracle_hold,oracle_rmse,oracle_raw_rmse,prediction_rmse,old_rule_F,old_rule_rmse,ratio,"
           "prediction_ratio,old_rule_ratio,expected_rmse,tune_seconds,warnings\n";
  }
  std::vector<double> rec_ratio, rec_pred, rec_old;
  std::vector<std::string> lines;
  if (markdown) {
    lines.push_back(
        "| class | qsmf recommended | recordings | tuned / oracle median | worst | prediction "
        "score median | "
        "worst | old rule median | worst | sentinels held | best held / best as values |");
    lines.push_back("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
  } else {
    char b[256];
    std::snprintf(b, sizeof b, "%-17s %-4s %4s  %-15s %-15s %-15s %-6s %s", "class", "rec", "n",
                  "tuned/oracle", "prediction", "old rule", "held", "held/raw");
    lines.push_back(b);
    std::snprintf(b, sizeof b, "%-17s %-4s %4s  %-7s %-7s %-7s %-7s %-7s %-7s", "", "", "",
                  "median", "worst", "median", "worst", "median", "worst");
    lines.push_back(b);
  }
  for (const RecordingClass* c : cls) {
    std::vector<double> ratio, pred, old, held_gain;
    int held = 0;
    for (int s = 0; s < seeds; ++s) {
      const Recording r = make_recording(*c, first + uint64_t(s));
      if (!rec_dir.empty()) write_recording(r, rec_dir);
      const Row row = validate(r);
      if (json)
        std::fprintf(stderr, "%s-%llu: %s", c->name.c_str(), (unsigned long long)r.seed,
                     row.tuned_json.c_str());
      ratio.push_back(row.ratio());
      pred.push_back(row.predicted.rmse / row.oracle.rmse);
      old.push_back(row.old_rule.rmse / row.oracle.rmse);
      held += row.tuned.hold ? 1 : 0;
      // What holding the sentinels buys at the best tuning: the oracle over both ways against
      // the oracle with the sentinels filtered as values.
      if (!c->sentinels.empty()) held_gain.push_back(row.oracle.rmse / row.oracle_raw.rmse);
      if (row.recommended) {
        rec_ratio.push_back(ratio.back());
        rec_pred.push_back(pred.back());
        if (std::isfinite(old.back())) rec_old.push_back(old.back());
      }
      if (rows) {
        std::string w;
        for (const auto& x : row.warnings) w += (w.empty() ? "" : " | ") + x;
        for (char& ch : w)
          if (ch == '"') ch = '\'';
        using qsmf::sim::fmt;
        rows << row.cls << "," << row.seed << "," << row.recommended << "," << row.samples << ","
             << row.T << "," << fmt(row.tuned.F, 6) << "," << row.tuned.alpha << ","
             << row.tuned.hold << "," << fmt(row.tuned.rmse, 6) << "," << fmt(row.oracle.F, 6)
             << "," << row.oracle.alpha << "," << row.oracle.hold << "," << fmt(row.oracle.rmse, 6)
             << "," << fmt(row.oracle_raw.rmse, 6) << "," << fmt(row.predicted.rmse, 6) << ","
             << fmt(row.old_rule.F, 6) << "," << fmt(row.old_rule.rmse, 6) << ","
             << fmt(row.ratio(), 5) << "," << fmt(pred.back(), 5) << "," << fmt(old.back(), 5)
             << "," << fmt(row.expected_rmse, 6) << "," << fmt(row.tune_seconds, 4) << ",\"" << w
             << "\"\n";
      }
    }
    char b[512];
    const std::string held_s =
        c->sentinels.empty() ? "-" : std::to_string(held) + "/" + std::to_string(seeds);
    const std::string gain_s = c->sentinels.empty() ? "-" : f3(median(held_gain));
    if (markdown)
      std::snprintf(b, sizeof b, "| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s |",
                    c->name.c_str(), c->recommended ? "yes" : "no", seeds,
                    f3(median(ratio)).c_str(), f3(worst(ratio)).c_str(), f3(median(pred)).c_str(),
                    f3(worst(pred)).c_str(), f3(median(old)).c_str(), f3(worst(old)).c_str(),
                    held_s.c_str(), gain_s.c_str());
    else
      std::snprintf(b, sizeof b, "%-17s %-4s %4d  %-7s %-7s %-7s %-7s %-7s %-7s %-6s %s",
                    c->name.c_str(), c->recommended ? "yes" : "no", seeds,
                    f3(median(ratio)).c_str(), f3(worst(ratio)).c_str(), f3(median(pred)).c_str(),
                    f3(worst(pred)).c_str(), f3(median(old)).c_str(), f3(worst(old)).c_str(),
                    held_s.c_str(), gain_s.c_str());
    lines.push_back(b);
    std::fprintf(stderr, "%s done\n", c->name.c_str());
  }
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  const double med = median(rec_ratio), wst = worst(rec_ratio);
  std::printf(
      "\nrecommended classes (%zu recordings): tuned/oracle median %s, worst %s (targets <= %.2f, "
      "<= %.2f); "
      "prediction score median %s, worst %s; old rule median %s, worst %s\n",
      rec_ratio.size(), f3(med).c_str(), f3(wst).c_str(), target_median, target_worst,
      f3(median(rec_pred)).c_str(), f3(worst(rec_pred)).c_str(), f3(median(rec_old)).c_str(),
      f3(worst(rec_old)).c_str());
  std::printf("issue 10's targets: median %s, worst %s\n", med <= target_median ? "met" : "MISSED",
              wst <= target_worst ? "met" : "MISSED");
  if (check) {
    if (rec_ratio.empty()) {
      std::fprintf(stderr, "qsmf-tune-validate: --check needs at least one recommended class\n");
      return 1;
    }
    if (!(med <= max_median) || !(wst <= max_worst)) {
      std::fprintf(stderr, "qsmf-tune-validate: FAILED: median %s (<= %.2f), worst %s (<= %.2f)\n",
                   f3(med).c_str(), max_median, f3(wst).c_str(), max_worst);
      return 1;
    }
    std::printf("check: passed (median <= %.2f, worst <= %.2f)\n", max_median, max_worst);
  }
  return 0;
}
