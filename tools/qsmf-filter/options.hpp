#pragma once
// qsmf-filter's command line: what the user asked for, checked for form (every option known,
// every value present and a number where a number is due, no option given twice, options that
// belong to another filter refused). Whether the numbers make a valid filter is decided by the
// core's check() functions when the filter is built (filter_runner.cpp).
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "qsmf/hal/dbc_signal.hpp"
#include "qsmf/registry/kinds.hpp"
#include "qsmf/sim/recording.hpp"

namespace qsmf::cli {

// Every problem with the command line or the input: main() prints it and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The registry's filters and number types, spelled as the registry names them (--filter
// esds-be, --type q16_16).
using FilterKind = registry::Kind;
using SampleType = registry::NumberType;

// A numeric option: the text as given (float filters re-parse it with strtof, so it is rounded
// once, straight to float) and its value as a double.
struct Number {
  bool given = false;
  std::string text;
  double value = 0.0;
};

struct Options {
  // The parameter named so, or one not given.
  const Number& param(std::string_view name) const;

  bool help = false;
  bool version = false;
  FilterKind filter = FilterKind::qsmf;
  SampleType type = SampleType::f64;
  // The filter's parameters by their registry names (F, alpha, T, cutoff, window, ...), each
  // given as --<name> with '_' written '-'; the window is a whole number.
  std::map<std::string, Number, std::less<>> params;
  Number x0, v0;
  // --velocity-stage RATIO: qsmf's x1 with the velocity of a Kalman filter on it; parse_options()
  // turns it into filter = velocity_stage with params["ratio"].
  Number velocity_stage;
  // --gated-stage RATIO (with --gate G): qsmf's x1 with the velocity of a Kalman filter on the
  // samples within G of it; parse_options() turns it into filter = gated_stage, params["ratio"].
  Number gated_stage;
  bool csv = false;
  bool header = false;                // --csv with a numbered column: skip the first line
  std::optional<std::string> column;  // 1-based number, or a header name
  // --csv --time-column N|NAME: each line's time stamp (seconds, ms with --time-unit ms, or a
  // clock time hh:mm:ss.fff); the filter steps over the measured dt (the float sliding mode
  // filters).
  std::optional<std::string> time_column;
  qsmf::sim::TimeUnit time_unit = qsmf::sim::TimeUnit::s;
  bool time_unit_given = false;
  // A DBC signal from a candump -l log instead of standard input (all three, or none).
  std::optional<std::string> candump, dbc, signal;  // signal: MESSAGE.SIGNAL
  std::optional<std::string> counter;               // a rolling counter of the same message
  std::optional<std::string> range;                 // --range as given: LO:HI or off
  hal::DbcRange dbc_range{};                        // ... read (Kind::dbc: the DBC's [min|max])
  bool T_from_timestamps = false;  // --T from-timestamps: T is the median dt of the log / CSV
  // --F auto (filter = auto) without --F-min and --F-max: the range is the one qsmf-tune would
  // search on the input (qsmf::tune::searched_F_range), the input then read whole first.
  bool F_range_from_input = false;
  std::optional<std::string> trace_params;  // --trace-params FILE: the live F and alpha per switch
};

// Throws UsageError naming the option and the reason.
Options parse_options(int argc, const char* const* argv);

// "s" or "ms"; a UsageError naming `option` otherwise (qsmf-tune reads --time-unit too).
qsmf::sim::TimeUnit parse_time_unit(std::string_view v, const char* option);

extern const char* const help_text;

}  // namespace qsmf::cli
