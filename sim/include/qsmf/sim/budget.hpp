#pragma once
// Per-sample cost: cycle counts around every step on the host (reported), instruction counts
// under callgrind (deterministic; what CI checks), and the budget file that bounds both.
//
// Budget file (sim/budgets.txt): one line per filter and policy, whitespace-separated:
//   filter  policy  instr_max  cycles_p99_max  ratio_p50_max
// instr_max bounds callgrind's instructions per step (tests/sim/callgrind_budget.sh checks it);
// cycles_p99_max bounds the host's p99 cycles per step and ratio_p50_max the p50 cycles relative
// to the Butterworth biquad (BWF) of the same policy measured in the same run (qsmf-sim --budget).
#include <cstdint>
#include <string>
#include <vector>

namespace qsmf::sim {

// The stress input every budget run uses: a noisy sine with single impulses, bursts, dropouts
// to 0 and to the maximum, saturation, NaN and out-of-range samples (a fixed seed).
std::vector<double> stress_input(size_t n, bool finite_only);
// Inputs of one kind each, so that the cost of every path is seen on its own (a slow path that is
// rare in the stress mix would hide in its average): "stress" (the mix above), "clean" (noisy
// sine only), "impulse" (every other sample a +-100 spike), "extreme" (alternating +-1e300, or
// the Q format's limits), "invalid" (NaN, +-Inf and beyond max/4 only: every sample refused; for
// fixed point, which has no invalid raw value, alternating raw min and max).
std::vector<double> class_input(const std::string& kind, size_t n, bool finite_only);
std::vector<std::string> input_classes();

struct CycleStats {
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
  size_t n = 0;
};
CycleStats summarise(std::vector<uint64_t> samples);

struct Target {
  std::string filter;  // qsmf, ESDS-BE, ESDS-Euler, BWF, median-5, 1euro
  std::string policy;  // double, float, q16
};
// Every filter and policy the budgets cover.
std::vector<Target> budget_targets();

// Runs `steps` steps of the target on the stress input; returns the sum of outputs (so that the
// work cannot be optimised away). The step itself is the noinline function measured_step, which
// the callgrind check collects (--toggle-collect=*measured_step*).
double run_steps(const Target& t, size_t steps, const std::string& input_class = "stress");

struct CycleRow {
  Target target;
  CycleStats stats;      // cycles per step, the timer's own overhead subtracted
  double ratio_p50 = 0;  // p50 / BWF's p50 of the same policy
};
// Measures every target; `overhead` receives the timer's own p50 (subtracted from the rows).
std::vector<CycleRow> measure_cycles(size_t samples, double& overhead, const char*& timer);

struct Budget {
  Target target;
  double instr_max = 0, cycles_p99_max = 0, ratio_p50_max = 0;
  int line = 0;
};
std::vector<Budget> load_budgets(const std::string& path);
const Budget* find_budget(const std::vector<Budget>& b, const Target& t);

}  // namespace qsmf::sim
