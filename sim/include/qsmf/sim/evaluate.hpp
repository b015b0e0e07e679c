#pragma once
// One scenario through every filter: the trace, the tuned bank, each run and its scores.
#include <string>
#include <vector>

#include "qsmf/sim/filters.hpp"
#include "qsmf/sim/metrics.hpp"
#include "qsmf/sim/scenario.hpp"
#include "qsmf/sim/trace.hpp"

namespace qsmf::sim {

struct FilterResult {
  FilterSpec spec;
  Run run;
  Metrics m;
};

struct ScenarioResult {
  std::string name;
  std::string units;
  double F = 0, alpha = 0;   // the headline qsmf's (the HIL node runs them)
  std::vector<double> held;  // the input values it holds (the node's no_echo = no-sample)
  QsmfChoice reference;      // the comparators' qsmf: the headline's, or qsmf-truthF's
  std::string F_rule;        // how they were chosen, for the table's header
  Trace trace;
  Bank bank;
  MetricWindows windows;
  std::vector<FilterResult> results;
  double zoom_t0 = 0, zoom_t1 = 0;
  std::vector<double> sentinels;  // the sensor's "no reading" values (for the tuner)
  // The row named filter, else the first whose name is filter-... ("median": median-N).
  const FilterResult* find(const std::string& filter) const;
};

// 95th-percentile longest burst of a scenario's impulse/dropout noise (0: none).
uint32_t burst_rule_length(const Scenario& s);
// What a user knows about the sensor: the values it writes for "no reading" (an ultrasonic
// sensor's no-echo value; the value of a dropout noise model without a sensor).
std::vector<double> sentinels_of(const Scenario& s);

// The headline qsmf runs the scenario's F if it gives one, else qsmf::tune's choice from the
// noisy input (filters.hpp); std::invalid_argument if that input cannot be tuned.
ScenarioResult evaluate(Scenario& s);
// A user's trace (no scenario file): F given (> 0, alpha <= 0 meaning 4), or, without F, chosen
// by qsmf::tune from the input alone (alpha too, unless alpha > 0 is given); then, with a truth
// column, the comparators get their own qsmf-truthF (F = 10 x max|truth''|).
ScenarioResult evaluate_trace(const std::string& name, Trace tr, double F, double alpha,
                              double settle, uint32_t longest_burst);

// The table (one row per scenario and filter) as CSV, and a fixed-width text version.
std::string table_csv_header();
std::string table_csv_rows(const ScenarioResult& r);
std::string table_text(const ScenarioResult& r);
// Per-sample traces: t,u,truth,truth_d, then y_<filter> and dy_<filter> for every filter.
void write_trace_csv(const ScenarioResult& r, const std::string& path);

}  // namespace qsmf::sim
