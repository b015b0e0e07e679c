#pragma once
// qsmf-filter's command line: what the user asked for, checked for form (every option known,
// every value present and a number where a number is due, no option given twice, options that
// belong to another filter refused). Whether the numbers make a valid filter is decided by the
// core's validate() functions when the filter is built (filter_runner.cpp).
#include <optional>
#include <stdexcept>
#include <string>

namespace qsmf::cli {

// Every problem with the command line or the input: main() prints it and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FilterKind { qsmf, esds_be, esds_euler, esds_rk4, butterworth, median, one_euro };
enum class SampleType { f64, f32, q16_16, q8_24, q24_8, q1_15 };

const char* name(FilterKind k);
const char* name(SampleType t);

// A numeric option: the text as given (float filters re-parse it with strtof, so it is rounded
// once, straight to float) and its value as a double.
struct Number {
  bool given = false;
  std::string text;
  double value = 0.0;
};

struct Options {
  bool help = false;
  bool version = false;
  FilterKind filter = FilterKind::qsmf;
  SampleType type = SampleType::f64;
  Number F, alpha, T;
  Number x0, v0;
  Number cutoff;                      // butterworth
  std::optional<long long> window;    // median
  Number min_cutoff, beta, d_cutoff;  // one-euro
  bool csv = false;
  bool header = false;                // --csv with a numbered column: skip the first line
  std::optional<std::string> column;  // 1-based number, or a header name
  // A DBC signal from a candump -l log instead of standard input (all three, or none).
  std::optional<std::string> candump, dbc, signal;  // signal: MESSAGE.SIGNAL
  std::optional<std::string> counter;               // a rolling counter of the same message
  bool T_from_timestamps = false;  // --T from-timestamps: dt from the log (T: the median dt)
};

// Throws UsageError naming the option and the reason.
Options parse_options(int argc, const char* const* argv);

extern const char* const help_text;

}  // namespace qsmf::cli
