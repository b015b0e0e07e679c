#pragma once
// A tuning result as text: JSON (the dict a script or the Python binding gets), the F/alpha/T
// lines of a qsmf-node [channel] section, and a page for a person. qsmf-tune prints exactly these.
#include <string>
#include <vector>

#include "qsmf/tune/tune.hpp"

namespace qsmf::tune {

// One JSON object: "F", "alpha", "T" (numbers), "hold_sentinels" (a boolean, only when
// sentinels were given), "objective" ("value", "derivative" or "both"), "expected_rmse" (x1's),
// "expected_rmse_x2" (x2's, per second), "expected_lag_s", for the objective both "both"
// ({"served", "x1_ratio", "x2_ratio", "value": {...}, "derivative": {...}}: each objective's own
// choice with "F", "alpha", ["hold_sentinels",] "expected_rmse", "expected_rmse_x2"),
// "velocity" (an object, only with the objective derivative: "estimator" "stage" or "x2",
// "ratio", "tracking_index"), "qsmf_filter_args" (strings: the qsmf-filter options that
// reproduce the choice, qsmf_filter_args()), "diagnostics" (an object), "warnings" (strings).
// Non-finite numbers are written as null. Ends with a newline.
std::string to_json(const Result& r);

// The qsmf-node [channel] keys of the choice: F and alpha first (with the objective derivative
// the chosen velocity's own), then `velocity` and the keys its stage takes (velocity_ratio, and
// velocity_gate for the gated stage); `drop`: the velocity keys it does not take. The one place
// the choice becomes keys: to_ini writes them, qsmf_filter_args turns them into options, and
// qsmf-tune --write-config sets them in a configuration.
struct NodeKey {
  std::string key, value;
};
struct NodeKeys {
  std::vector<NodeKey> set;
  std::vector<std::string> drop;
};
NodeKeys node_keys(const Result& r);

// --F F --alpha A --T T, and --velocity-stage RATIO or --gated-stage RATIO --gate G where a stage
// was chosen: the choice as qsmf-filter takes it (how to feed it the input, and held sentinels
// as nan, is the caller's).
std::vector<std::string> qsmf_filter_args(const Result& r);

// "F = ...\nalpha = ...\nT = ...\n" (and the velocity's keys, node_keys) after a comment line;
// with hold_sentinels a comment says to set the channel's no_echo = no-sample.
std::string to_ini(const Result& r);

// What the page's qsmf-filter command line needs to know about the input.
struct TextContext {
  std::vector<double> sentinels;   // turned into nan by the command when they should be held
  std::string filter_input;        // qsmf-filter's options for the input, e.g. "--csv --column 2"
  bool filter_command = true;      // false: the input is not one qsmf-filter reads (a CAN log)
  bool filter_reads_stdin = true;  // false: filter_input names the input's files (--candump ...)
};

// For the objective both: whether one choice serves both outputs, and how close it got.
std::string both_verdict(const Result& r);

// The choice, the diagnostics, the warnings and a qsmf-filter command line.
std::string to_text(const Result& r, const TextContext& context = {});

// The shortest decimal that reads back as exactly x (%.{1..17}g).
std::string shortest(double x);

}  // namespace qsmf::tune
