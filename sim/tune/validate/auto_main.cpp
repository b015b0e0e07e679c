// qsmf-auto-validate: qsmf::AutoFilter against the truth (auto_validate.hpp, docs/tuning.md
// "Self-tuning").
//   qsmf-auto-validate [--seeds N] [--first-seed S] [--part changing|stationary|all]
//                      [--memory S | --memory-fraction F] [--start FRACTION]
//                      [--settle FRACTION] [--objective value|derivative] [--alpha 4|auto]
//                      [--search auto|hill|ladder] [--markdown]
//                      [--trace FILE.csv] [--detail]
//                      [--check [--max-changing M] [--max-median M] [--max-worst W]
//                               [--no-beat-single]]
// Prints, per class, the median and worst of a recording's figure: on the changing classes its
// worst regime's RMSE over that regime's own best fixed (F, alpha), beside the same for the best
// single fixed (F, alpha) of the recording; on the stationary classes its RMSE over the offline
// tuner's and the times it takes from 100 x too high and too low. --check exits 1 unless issue
// 21's targets hold (or the limits given): changing median <= 1.15 and each changing class's
// median below the best single fixed's; stationary median <= 1.10 and worst <= 1.30 over the
// recommended classes. --objective derivative runs AutoFilter's objective derivative and judges
// x2 against the truth's derivative the same way (each regime's best fixed for x2; the offline
// tuner's objective derivative's x2).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "auto_recordings.hpp"
#include "auto_validate.hpp"
#include "program.hpp"
#include "qsmf/sim/text.hpp"
#include "recordings.hpp"
#include "stats.hpp"

namespace {

using namespace qsmf::tune::validate;

constexpr double target_changing = 1.15;                     // issue 21: per regime
constexpr double target_median = 1.10, target_worst = 1.30;  // issue 21: stationary

const char* const usage_text =
    "usage: qsmf-auto-validate [--seeds N] [--first-seed S] [--part changing|stationary|all]\n"
    "                          [--memory S | --memory-fraction F] [--start FRACTION]\n"
    "                          [--settle FRACTION] [--objective value|derivative]\n"
    "                          [--alpha 4|auto] [--search auto|hill|ladder] [--markdown]\n"
    "                          [--trace FILE.csv] [--detail]\n"
    "                          [--check [--max-changing M] [--max-median M] [--max-worst W]\n"
    "                                   [--no-beat-single]]\n"
    "       qsmf-auto-validate --help | --version\n"
    "qsmf::AutoFilter<double, 8> against the truth (docs/tuning.md, \"Self-tuning\"): per class "
    "of\n"
    "changing recordings the worst regime's RMSE over that regime's best fixed (F, alpha), beside\n"
    "the best single fixed (F, alpha); per stationary class the RMSE over the offline tuner's and\n"
    "the time to converge from 100 x too high and too low. --check exits 1 unless the changing\n"
    "median <= --max-changing (1.15) and, unless --no-beat-single, every changing class's median\n"
    "is below the best single fixed's; and the recommended stationary median <= --max-median\n"
    "(1.10) and worst <= --max-worst (1.30): issue 21's targets by default. --objective\n"
    "derivative: AutoFilter's objective derivative, every RMSE x2's against the truth's\n"
    "derivative (the regimes' best fixed for x2; the offline tuner's objective derivative).\n"
    "--search: AutoParams::search, auto (default: hill for the value at a fixed alpha, else the\n"
    "ladder), hill (two lanes that climb towards the better F) or ladder (8 rungs). --detail:\n"
    "every recording's figures on stderr.\n";

[[noreturn]] void usage(const std::string& why) {
  const char* const hint = " (see --help)";
  std::fprintf(stderr, "qsmf-auto-validate: %s%s\n", why.c_str(), why.ends_with(hint) ? "" : hint);
  std::exit(2);
}

std::string mw(const std::vector<double>& v, bool markdown) {
  return f3(median(v)) + (markdown ? " | " : " ") + f3(worst(v));
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 3;
  uint64_t first = 1;
  std::string part = "all", trace_path;
  bool markdown = false, check = false, detail = false;
  AutoOptions opt;
  double max_changing = target_changing, max_median = target_median, max_worst = target_worst;
  bool beat_single = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(qsmf::program::missing_value(a));
      return argv[++i];
    };
    auto number = [&](double lo) {
      const std::string v = value();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end || !(x > lo) || !std::isfinite(x))
        usage(a + ": '" + v + "' is not a number above " + qsmf::sim::fmt(lo, 3));
      return x;
    };
    if (a == "--help" || a == "-h") {
      std::fputs(usage_text, stdout);
      return 0;
    } else if (a == "--version") {
      return qsmf::program::print_version("qsmf-auto-validate");
    } else if (a == "--seeds")
      seeds = int(number(0));
    else if (a == "--first-seed")
      first = uint64_t(number(0));
    else if (a == "--part") {
      part = value();
      if (part != "changing" && part != "stationary" && part != "all")
        usage("--part: '" + part + "' is not changing, stationary or all");
    } else if (a == "--memory")
      opt.memory_s = number(0);
    else if (a == "--memory-fraction")
      opt.memory_fraction = number(0);
    else if (a == "--start")
      opt.start = number(-1e-9);
    else if (a == "--settle")
      opt.settle = number(0);
    else if (a == "--objective") {
      const std::string v = value();
      if (v != "value" && v != "derivative")
        usage("--objective: '" + v + "' is not value or derivative");
      opt.derivative = v == "derivative";
    } else if (a == "--alpha") {
      const std::string v = value();
      if (v != "auto" && v != "4") usage("--alpha: '" + v + "' is not auto or 4");
      opt.adapt_alpha = v == "auto";
    } else if (a == "--search") {
      const std::string v = value();
      if (v != "ladder" && v != "hill" && v != "auto")
        usage("--search: '" + v + "' is not auto, hill or ladder");
      opt.search = v == "hill"     ? qsmf::AutoSearch::hill
                   : v == "ladder" ? qsmf::AutoSearch::ladder
                                   : qsmf::AutoSearch::automatic;
    } else if (a == "--markdown")
      markdown = true;
    else if (a == "--trace")
      trace_path = value();
    else if (a == "--check")
      check = true;
    else if (a == "--max-changing")
      max_changing = number(0);
    else if (a == "--max-median")
      max_median = number(0);
    else if (a == "--max-worst")
      max_worst = number(0);
    else if (a == "--no-beat-single")
      beat_single = false;
    else if (a == "--detail")
      detail = true;
    else
      usage("unknown option '" + a + "'");
  }
  bool ok = true;
  std::ofstream trace;
  if (!trace_path.empty()) {
    trace.open(trace_path);
    if (!trace) usage("--trace: cannot write '" + trace_path + "'");
    // "live": AutoFilter's F from t0 (its start and each switch); "best": a regime's own best
    // fixed F at AutoFilter's alpha, over the regime's judged samples [t0, t1).
    trace << "class,seed,kind,t0,t1,F\n";
  }
  if (part != "stationary") {
    std::printf(markdown ? "| class | recordings | AutoFilter median | worst | best single fixed "
                           "median | worst | switches (median) |\n|---|---|---|---|---|---|---|\n"
                         : "changing class            n  auto med/worst  single fixed med/worst  "
                           "switches\n");
    std::vector<double> all_auto;
    for (const auto& c : changing_classes()) {
      std::vector<double> a, s, sw;
      for (int k = 0; k < seeds; ++k) {
        const ChangingRow row = validate_changing(c.make(first + uint64_t(k)), opt);
        a.push_back(row.auto_worst());
        s.push_back(row.single_worst());
        sw.push_back(row.switches);
        if (trace) {
          const double T = row.T;
          for (const auto& [t, F] : row.F_trace)
            trace << c.name << "," << row.seed << ",live," << t << ",," << F << "\n";
          for (const Regime& g : row.regimes)
            trace << c.name << "," << row.seed << ",best," << double(g.from) * T << ","
                  << double(g.to) * T << "," << g.best_F_at_alpha << "\n";
        }
        if (detail) {
          std::fprintf(stderr, "%s seed %llu: start F %.4g, single fixed F %.4g alpha %g\n",
                       c.name.c_str(), (unsigned long long)row.seed, row.start_F, row.single_F,
                       row.single_alpha);
          for (const Regime& g : row.regimes)
            std::fprintf(stderr,
                         "  samples %zu-%zu: auto %.4g, own best %.4g (F %.4g alpha %g; at "
                         "auto's alpha %.4g, F %.4g), single %.4g\n",
                         g.from, g.to, g.auto_rmse, g.best_rmse, g.best_F, g.best_alpha,
                         g.best_at_alpha, g.best_F_at_alpha, g.single_rmse);
          for (const auto& [t, F] : row.F_trace) std::fprintf(stderr, "  t %.2f s: F %.4g\n", t, F);
        }
      }
      all_auto.insert(all_auto.end(), a.begin(), a.end());
      if (beat_single && !(median(a) < median(s))) ok = false;
      std::printf(markdown ? "| %s | %d | %s | %s | %s |\n" : "%-24s %2d  %s  %s  %s\n",
                  c.name.c_str(), seeds, mw(a, markdown).c_str(), mw(s, markdown).c_str(),
                  qsmf::sim::fmt(median(sw), 3).c_str());
      std::fflush(stdout);
    }
    const double med = median(all_auto);
    std::printf(
        "\nchanging classes: AutoFilter's worst regime over its own best fixed, median %s "
        "(target <= %.2f), worst %s\n\n",
        f3(med).c_str(), target_changing, f3(worst(all_auto)).c_str());
    if (!(med <= max_changing)) ok = false;
  }
  if (part != "changing") {
    std::printf(markdown
                    ? "| class | recommended | recordings | AutoFilter / tuner median | worst | "
                      "from 100x high (s, median) | from 100x low (s, median) | length (s) "
                      "|\n|---|---|---|---|---|---|---|---|\n"
                    : "stationary class   rec  n  auto/tuner med/worst  from-high s  from-low s  "
                      "length s\n");
    std::vector<double> rec;
    for (const auto& c : classes()) {
      std::vector<double> r, hi, lo, len;
      for (int k = 0; k < seeds; ++k) {
        const StationaryRow row = validate_stationary(make_recording(c, first + uint64_t(k)), opt);
        r.push_back(row.ratio());
        hi.push_back(row.converge_high_s);
        lo.push_back(row.converge_low_s);
        len.push_back(row.seconds);
        if (detail)
          std::fprintf(stderr,
                       "%s seed %llu: auto/tuner %.4g (from %.2f s); tuner F %.4g alpha %g; "
                       "AutoFilter's F at the end %.4g after %u switches\n",
                       c.name.c_str(), (unsigned long long)row.seed, row.ratio(), row.from_s,
                       row.tuned_F, row.tuned_alpha, row.auto_F, row.switches);
      }
      if (c.recommended) rec.insert(rec.end(), r.begin(), r.end());
      std::printf(
          markdown ? "| %s | %s | %d | %s | %s | %s | %s |\n" : "%-18s %-4s %2d  %s  %s  %s  %s\n",
          c.name.c_str(), c.recommended ? "yes" : "no", seeds, mw(r, markdown).c_str(),
          f3(median(hi)).c_str(), f3(median(lo)).c_str(), f3(median(len)).c_str());
      std::fflush(stdout);
    }
    const double med = median(rec), wst = worst(rec);
    std::printf(
        "\nrecommended stationary classes: AutoFilter / offline tuner median %s (target "
        "<= %.2f), worst %s (target <= %.2f)\n",
        f3(med).c_str(), target_median, f3(wst).c_str(), target_worst);
    if (!(med <= max_median) || !(wst <= max_worst)) ok = false;
  }
  if (check) {
    if (!ok) {
      std::fprintf(stderr, "qsmf-auto-validate: FAILED: a target of issue 21 is missed\n");
      return 1;
    }
    std::printf("check: passed\n");
  }
  return 0;
}
