// qsmf-sim: runs scenarios (or a user's CSV) through qsmf and its comparators, prints the table,
// writes it and the per-sample traces as CSV; --budget measures cycles per step against the budget
// file. Exit status: 0 ok, 1 a budget is broken, 2 bad options or files.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "data_dir.hpp"
#include "program.hpp"
#include "qsmf/sim/budget.hpp"
#include "qsmf/sim/evaluate.hpp"
#include "qsmf/sim/hil.hpp"
#include "qsmf/sim/scenario.hpp"
#include "qsmf/sim/text.hpp"

namespace {

using namespace qsmf::sim;

const char* usage =
    "usage: qsmf-sim [options]\n"
    "  (no option)              run every scenario in the scenario directory\n"
    "  --scenario NAME[,NAME]   run these (a name from --list, or a path to an .ini file)\n"
    "  --scenarios DIR          scenario directory (default: DATA/scenarios)\n"
    "  --list                   list the scenarios and exit\n"
    "  --input FILE.csv         run a CSV (header line; columns t/time optional) through all "
    "filters\n"
    "    --column NAME          its input column (default: the first that is not time or truth)\n"
    "    --truth-column NAME    its truth column, to score against (optional)\n"
    "    --T SECONDS            sample period (required with --input)\n"
    "    --F VALUE --alpha A    qsmf's parameters (alpha 4); without --F tuned from the input\n"
    "                           alone (qsmf-tune's method; alpha too, unless --alpha is given),\n"
    "                           and with a truth column the comparators get qsmf-truthF (F = 10\n"
    "                           x the truth's largest acceleration)\n"
    "    --settle SECONDS       score from this time on (default 0)\n"
    "    --burst L              longest impulse burst expected, for the median rule N = 2L+1 (1)\n"
    "  --out DIR                write table.csv and <scenario>.trace.csv here (default: sim-out)\n"
    "  --no-traces              write only the table\n"
    "  --budget                 measure cycles per step of every filter and policy, check them\n"
    "    --budgets FILE         budget file (default: DATA/budgets.txt)\n"
    "    --samples N            steps measured per filter (default 200000)\n"
    "  --hil                    hardware in the loop: play the scenario's sensor frames onto the\n"
    "                           interface at its rate, let qsmf-node filter them with the\n"
    "                           headline qsmf's F and alpha, score its output frames exactly as\n"
    "                           offline (needs a sensor scenario and a vcan0:\n"
    "                           tools/vcan/vcan-run -- qsmf-sim --hil ...)\n"
    "    --interface IF         SocketCAN interface (default vcan0)\n"
    "    --node PATH            qsmf-node (default: beside qsmf-sim)\n"
    "    --speed X              play X times faster than the scenario's rate (default 1)\n"
    "  --hil-replay             the same through qsmf-node --replay (candump logs, no bus)\n"
    "  --check                  with --hil/--hil-replay: exit 1 unless every output frame arrived\n"
    "                           and equals the offline reference\n"
    "  --quiet                  no progress on stderr\n"
    "  --help                   this text\n"
    "  --version                the version (and the git revision it was built from)\n"
    "DATA is ../share/qsmf/sim from the program's directory when qsmf is installed, else the\n"
    "source tree's sim/ (a program in its build tree); --list names the directory it uses.\n";

struct Options {
  std::vector<std::string> scenarios;
  std::string scenario_dir = default_data_dir() + "/scenarios";
  bool list = false;
  std::string input, column, truth_column;
  double T = 0, F = 0, alpha = 0, settle = 0;  // alpha 0: not given
  uint32_t burst = 1;
  std::string out = "sim-out";
  bool traces = true;
  bool budget = false;
  std::string budgets = default_data_dir() + "/budgets.txt";
  size_t samples = 200000;
  bool quiet = false;
  bool hil = false, hil_replay = false, check = false;
  std::string interface = "vcan0", node;
  double speed = 1.0;
};

// One line, ending with the pointer to --help that the shared messages (qsmf::program) carry.
[[noreturn]] void bad(const std::string& msg) {
  const char* const hint = " (see --help)";
  std::fprintf(stderr, "qsmf-sim: %s%s\n", msg.c_str(), msg.ends_with(hint) ? "" : hint);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) bad(qsmf::program::missing_value(a));
      return argv[++i];
    };
    auto number = [&]() {
      const std::string v = value();
      try {
        return parse_double(v, "option " + a);
      } catch (const std::exception& e) { bad(e.what()); }
    };
    if (a == "--help" || a == "-h") {
      std::fputs(usage, stdout);
      std::exit(0);
    } else if (a == "--version") {
      std::exit(qsmf::program::print_version("qsmf-sim"));
    } else if (a == "--scenario") {
      for (const auto& s : split(value(), ","))
        if (!trim(s).empty()) o.scenarios.push_back(trim(s));
    } else if (a == "--scenarios")
      o.scenario_dir = value();
    else if (a == "--list")
      o.list = true;
    else if (a == "--input")
      o.input = value();
    else if (a == "--column")
      o.column = value();
    else if (a == "--truth-column")
      o.truth_column = value();
    else if (a == "--T") {
      o.T = number();
      if (!(o.T > 0)) bad("--T must be > 0");
    } else if (a == "--F") {
      o.F = number();
      if (!(o.F > 0)) bad("--F must be > 0");
    } else if (a == "--alpha") {
      o.alpha = number();
      if (!(o.alpha >= 1)) bad("--alpha must be >= 1");
    } else if (a == "--settle") {
      o.settle = number();
      if (!(o.settle >= 0)) bad("--settle must be >= 0");
    } else if (a == "--burst") {
      const double b = number();
      if (!(b >= 1 && b <= 31)) bad("--burst must be 1..31");
      o.burst = uint32_t(b);
    } else if (a == "--out")
      o.out = value();
    else if (a == "--no-traces")
      o.traces = false;
    else if (a == "--budget")
      o.budget = true;
    else if (a == "--budgets")
      o.budgets = value();
    else if (a == "--samples") {
      const double s = number();
      if (!(s >= 1000)) bad("--samples must be >= 1000");
      o.samples = size_t(s);
    } else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--hil")
      o.hil = true;
    else if (a == "--hil-replay")
      o.hil_replay = true;
    else if (a == "--check")
      o.check = true;
    else if (a == "--interface")
      o.interface = value();
    else if (a == "--node")
      o.node = value();
    else if (a == "--speed") {
      o.speed = number();
      if (!(o.speed > 0 && o.speed <= 1000)) bad("--speed must be in (0, 1000]");
    } else
      bad(qsmf::program::unknown_option(a));
  }
  if (!o.input.empty()) {  // every missing option in one message
    // (--F is not required: without it and without a truth column, the input is tuned.)
    std::vector<std::string> missing;
    if (!(o.T > 0)) missing.push_back("--T (the sample period in seconds)");
    if (!missing.empty()) {
      std::string list = missing[0];
      for (size_t i = 1; i < missing.size(); ++i) list += " and " + missing[i];
      bad("--input needs " + list);
    }
  }
  if (!o.input.empty() && !o.scenarios.empty()) bad("--input and --scenario are exclusive");
  if (o.input.empty() && (!o.column.empty() || !o.truth_column.empty()))
    bad("--column/--truth-column need --input");
  if ((o.hil || o.hil_replay) && !o.input.empty())
    bad("--hil needs scenarios with sensor frames, not --input");
  if (o.hil && o.hil_replay) bad("--hil and --hil-replay are exclusive");
  if (o.check && !o.hil && !o.hil_replay) bad("--check goes with --hil or --hil-replay");
  if (o.node.empty()) {
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n > 0) {
      self[n] = 0;
      o.node = (std::filesystem::path(self).parent_path() / "qsmf-node").string();
    } else
      o.node = "qsmf-node";
  }
  return o;
}

std::string resolve(const Options& o, const std::string& name) {
  if (name.find('/') != std::string::npos ||
      (name.size() > 4 && name.substr(name.size() - 4) == ".ini"))
    return name;
  const std::string p = o.scenario_dir + "/" + name + ".ini";
  if (!std::filesystem::exists(p)) {
    std::string known;
    for (const auto& f : scenario_files(o.scenario_dir))
      known += " " + std::filesystem::path(f).stem().string();
    bad("no scenario '" + name + "' in " + o.scenario_dir + " (known:" + known + ")");
  }
  return p;
}

int run_budget(const Options& o) {
  const std::vector<Budget> budgets = load_budgets(o.budgets);
  double overhead = 0;
  const char* timer = "";
  if (!o.quiet) std::fprintf(stderr, "measuring %zu steps per filter and policy ...\n", o.samples);
  const auto rows = measure_cycles(o.samples, overhead, timer);
  std::printf(
      "per-sample cost, %s; timer overhead %.0f subtracted; stress input: impulses, bursts, "
      "dropouts to 0 and max, saturation, NaN, +-Inf, out of range\n",
      timer, overhead);
  std::printf("%-11s %-7s %8s %8s %8s %8s %9s   %s\n", "filter", "policy", "p50", "p99", "p99.9",
              "max", "p50/BWF", "budget p99 / ratio");
  int broken = 0;
  std::string names;
  for (const CycleRow& r : rows) {
    const Budget* b = find_budget(budgets, r.target);
    std::string verdict = "no budget";
    if (b) {
      const bool over_c = r.stats.p99 > b->cycles_p99_max;
      const bool over_r = r.ratio_p50 > b->ratio_p50_max;
      verdict = fmt(b->cycles_p99_max, 5) + " / " + fmt(b->ratio_p50_max, 3) +
                (over_c || over_r ? "  BROKEN" : "  ok");
      if (over_c || over_r) {
        ++broken;
        names +=
            "  " + r.target.filter + " " + r.target.policy + ": " +
            (over_c ? "p99 " + fmt(r.stats.p99, 5) + " > " + fmt(b->cycles_p99_max, 5) + " cycles "
                    : "") +
            (over_r ? "p50 ratio " + fmt(r.ratio_p50, 3) + " > " + fmt(b->ratio_p50_max, 3) : "") +
            " (" + o.budgets + ":" + std::to_string(b->line) + ")\n";
      }
    }
    std::printf("%-11s %-7s %8.0f %8.0f %8.0f %8.0f %9.2f   %s\n", r.target.filter.c_str(),
                r.target.policy.c_str(), r.stats.p50, r.stats.p99, r.stats.p999, r.stats.max,
                r.ratio_p50, verdict.c_str());
  }
  std::filesystem::create_directories(o.out);
  std::ofstream csv(o.out + "/budget.csv");
  csv << "filter,policy,p50,p99,p999,max,ratio_p50_to_bwf,timer_overhead\n";
  for (const CycleRow& r : rows)
    csv << r.target.filter << "," << r.target.policy << "," << r.stats.p50 << "," << r.stats.p99
        << "," << r.stats.p999 << "," << r.stats.max << "," << fmt(r.ratio_p50, 4) << ","
        << overhead << "\n";
  if (broken) {
    std::fprintf(stderr, "qsmf-sim: %d budget(s) broken:\n%s", broken, names.c_str());
    return 1;
  }
  return 0;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

// Runs one scenario through qsmf-node (live or replay), appends the rows "qsmf-wire" (the offline
// reference as the wire carries it) and "qsmf-HIL" (what came back), prints the summary.
// Returns false when --check is on and the run is not exact.
bool run_hil(const Options& o, const Scenario& s, ScenarioResult& r) {
  const WireSetup w = wire_setup(s, r);
  const std::vector<qsmf::hal::CanFrame> frames = sensor_frames(r.trace, w);
  const WireRun ref = offline_wire(r, w);
  const std::string work = o.out + "/hil-" + s.name;
  WireRun got;
  if (o.hil) {
    LiveOptions lo;
    lo.node = o.node;
    lo.interface = o.interface;
    lo.speed = o.speed;
    lo.work_dir = work;
    lo.quiet = o.quiet;
    if (!o.quiet)
      std::fprintf(stderr, "  hil: %zu frames onto %s every %.3g ms (speed %g) ...\n",
                   frames.size(), o.interface.c_str(), s.T / o.speed * 1e3, o.speed);
    got = run_live(frames, w, s.T, r.trace.size(), lo);
  } else {
    got = run_replay(o.node, frames, w, s.T, r.trace.size(), work);
  }
  const HilComparison c = compare(r, ref, got);
  const FilterResult* headline = r.find("qsmf");  // what the node runs (offline_wire's reference)
  FilterResult wire{qsmf_double(r.F, r.alpha, r.trace.T),
                    {ref.y, ref.dy, headline ? headline->run.rejected : 0},
                    c.offline};
  wire.spec.name = "qsmf-wire";
  wire.spec.tuning = "offline, wire LSB";
  FilterResult hil{
      qsmf_double(r.F, r.alpha, r.trace.T), {got.y, got.dy, got.rejected_frames}, c.hil};
  hil.spec.name = o.hil ? "qsmf-HIL" : "qsmf-replay";
  hil.spec.tuning = o.hil ? "qsmf-node on " + o.interface : "qsmf-node --replay";
  r.results.push_back(wire);
  r.results.push_back(hil);
  std::printf(
      "%s %s: frames sent %zu, outputs expected %zu, received %zu, lost %zu, late %zu, rejected "
      "%zu, "
      "malformed %zu; equal to the offline reference: %s",
      o.hil ? "HIL" : "replay", s.name.c_str(), frames.size(), got.expected, got.received, got.lost,
      got.late, got.rejected_frames, got.bad,
      c.mismatches == 0 ? "yes, every sample"
                        : (std::to_string(c.mismatches) + " samples differ, first at " +
                           std::to_string(c.first_mismatch))
                              .c_str());
  if (!got.latency_us.empty())
    std::printf(
        "; latency (node output kernel time - sim send time) p50 %.0f us, p99 %.0f us, max %.0f us",
        quantile(got.latency_us, 0.5), quantile(got.latency_us, 0.99),
        quantile(got.latency_us, 1.0));
  std::printf("\n");
  std::filesystem::create_directories(o.out);
  std::ofstream f(o.out + "/" + s.name + ".hil.csv");
  f << "t,truth,y_reference,dy_reference,y_node,dy_node,status\n";
  for (size_t k = 0; k < ref.y.size(); ++k)
    f << fmt(r.trace.t[k], 10) << "," << fmt(r.trace.truth[k], 10) << "," << fmt(ref.y[k], 10)
      << "," << fmt(ref.dy[k], 10) << "," << fmt(got.y[k], 10) << "," << fmt(got.dy[k], 10) << ","
      << int(got.status[k]) << "\n";
  std::ofstream(o.out + "/" + s.name + ".node-stats.txt") << got.node_stats;
  return !o.check || (c.mismatches == 0 && got.lost == 0 && got.received == got.expected);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    if (o.budget) return run_budget(o);
    if (o.list) {
      if (!o.quiet) std::fprintf(stderr, "scenarios in %s:\n", o.scenario_dir.c_str());
      for (const auto& f : scenario_files(o.scenario_dir)) {
        const Scenario s = load_scenario(f);
        std::printf("%-22s %s\n", s.name.c_str(), s.description.c_str());
      }
      return 0;
    }
    std::vector<ScenarioResult> results;
    bool hil_failed = false;
    const auto t0 = std::chrono::steady_clock::now();
    if (!o.input.empty()) {
      Trace tr = read_csv_trace(o.input, o.T, o.column, o.truth_column);
      if (!o.quiet) std::fprintf(stderr, "%s: %zu samples\n", o.input.c_str(), tr.size());
      try {
        results.push_back(evaluate_trace(std::filesystem::path(o.input).stem().string(),
                                         std::move(tr), o.F, o.alpha, o.settle, o.burst));
      } catch (const std::invalid_argument& e) { bad(o.input + ": " + e.what()); }
    } else {
      std::vector<std::string> files;
      if (o.scenarios.empty())
        files = scenario_files(o.scenario_dir);
      else
        for (const auto& n : o.scenarios) files.push_back(resolve(o, n));
      if (files.empty()) bad("no scenarios in " + o.scenario_dir);
      std::vector<Scenario> sc;
      for (const auto& f : files)
        sc.push_back(load_scenario(f));  // all parse errors before any work
      if (o.hil || o.hil_replay)
        for (const auto& s : sc)
          if (s.sensor == SensorKind::none)
            bad(s.name +
                ": --hil needs a scenario with sensor = ultrasonic or encoder (e.g. "
                "ultrasonic-0cm, encoder)");
      for (size_t i = 0; i < sc.size(); ++i) {
        const auto a = std::chrono::steady_clock::now();
        results.push_back(evaluate(sc[i]));
        if (!o.quiet)
          std::fprintf(stderr, "[%zu/%zu] %-20s %7zu samples  %.1f s\n", i + 1, sc.size(),
                       sc[i].name.c_str(), results.back().trace.size(),
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
        if (o.hil || o.hil_replay) {
          if (!run_hil(o, sc[i], results.back())) hil_failed = true;
        }
      }
    }
    std::filesystem::create_directories(o.out);
    std::ofstream table(o.out + "/table.csv");
    if (!table) bad(o.out + "/table.csv: cannot write");
    table << table_csv_header();
    // What the plot script needs beside the traces.
    std::ofstream meta(o.out + "/meta.csv");
    meta << "scenario,units,zoom_t0,zoom_t1,T,F,alpha,bwf_cutoff,bwf_smooth_cutoff,median_N\n";
    for (const auto& r : results)
      meta << r.name << "," << r.units << "," << r.zoom_t0 << "," << r.zoom_t1 << "," << r.trace.T
           << "," << fmt(r.F, 8) << "," << r.alpha << "," << fmt(r.bank.bwf_cutoff, 6) << ","
           << fmt(r.bank.bwf_smooth_cutoff, 6) << "," << r.bank.median_N << "\n";
    for (const auto& r : results) {
      std::fputs(table_text(r).c_str(), stdout);
      std::fputs("\n", stdout);
      table << table_csv_rows(r);
      if (o.traces) write_trace_csv(r, o.out + "/" + r.name + ".trace.csv");
    }
    if (hil_failed) {
      std::fprintf(
          stderr,
          "qsmf-sim: HIL check failed: outputs lost or different from the offline reference\n");
      return 1;
    }
    if (!o.quiet)
      std::fprintf(stderr, "wrote %s/table.csv%s (%.1f s)\n", o.out.c_str(),
                   o.traces ? " and traces" : "",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qsmf-sim: %s\n", e.what());
    return 2;
  }
}
