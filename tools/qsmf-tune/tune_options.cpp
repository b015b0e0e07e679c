#include "tune_options.hpp"

#include <cmath>
#include <string_view>

#include "program.hpp"
#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/sim/recording.hpp"

namespace qsmf::cli {
namespace {

using std::string_view;

double number(string_view option, string_view v) {
  const auto x = qsmf::sim::read_double(v);
  if (!x)
    throw UsageError(std::string(option) + ": '" + qsmf::hal::escape_text(v) + "' is not a number");
  return *x;
}

}  // namespace

TuneOptions parse_tune_options(int argc, const char* const* argv) {
  TuneOptions o;
  std::vector<std::string> seen;
  auto once = [&](const std::string& opt) {
    for (const auto& s : seen)
      if (s == opt) throw UsageError(opt + " is given twice");
    seen.push_back(opt);
  };
  for (int i = 1; i < argc; ++i) {
    const string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      o.help = true;
      return o;
    }
    if (arg == "--version") {
      o.version = true;
      return o;
    }
    if (arg.size() < 3 || arg.substr(0, 2) != "--")
      throw UsageError("unexpected argument '" + qsmf::hal::escape_text(arg) +
                       "' (the recording is read from standard input; see --help)");
    string_view opt = arg;
    std::optional<string_view> inline_value;
    if (const size_t eq = arg.find('='); eq != string_view::npos) {
      opt = arg.substr(0, eq);
      inline_value = arg.substr(eq + 1);
    }
    const std::string option = qsmf::hal::escape_text(opt);  // quoted in every message
    auto value = [&]() -> string_view {
      if (inline_value) return *inline_value;
      if (i + 1 >= argc) throw UsageError(program::missing_value(opt));
      return argv[++i];
    };
    auto flag = [&](bool& target) {
      if (inline_value) throw UsageError(option + " takes no value");
      once(option);
      target = true;
    };
    auto text = [&](std::string& target) {
      once(option);
      const string_view v = value();
      if (v.empty()) throw UsageError(program::missing_value(opt));
      target = std::string(v);
    };
    if (opt == "--T") {
      once(option);
      o.T_text = std::string(value());
      o.T = number(opt, o.T_text);
      if (!(std::isfinite(*o.T) && *o.T > 0))
        throw UsageError("--T " + o.T_text + ": the sampling period must be finite and > 0");
    } else if (opt == "--sentinel") {  // repeatable
      const double s = number(opt, value());
      if (!std::isfinite(s)) throw UsageError("--sentinel: a sentinel must be a finite number");
      o.sentinels.push_back(s);
    } else if (opt == "--alpha") {
      once(option);
      const string_view v = value();
      for (size_t b = 0; b <= v.size();) {
        size_t e = v.find(',', b);
        if (e == string_view::npos) e = v.size();
        const double a = number(opt, v.substr(b, e - b));
        if (!(std::isfinite(a) && a >= 1))
          throw UsageError("--alpha " + qsmf::hal::escape_text(v) +
                           ": every alpha must be finite and >= 1");
        o.alphas.push_back(a);
        b = e + 1;
      }
    } else if (opt == "--range") {
      once(option);
      // qsmf-filter's and the node's reader: one syntax and one message for the three.
      const string_view v = value();
      std::string why;
      if (!qsmf::hal::parse_range(v, o.dbc_range, why)) throw UsageError("--range: " + why);
      o.range_text = std::string(v);
      if (o.dbc_range.kind == qsmf::hal::DbcRange::Kind::bounds)
        o.range = qsmf::tune::Range{o.dbc_range.min, o.dbc_range.max};
    } else if (opt == "--csv") {
      flag(o.csv);
    } else if (opt == "--header") {
      flag(o.header);
    } else if (opt == "--column") {
      std::string c;
      text(c);
      o.column = c;
    } else if (opt == "--time-column") {
      std::string c;
      text(c);
      o.time_column = c;
    } else if (opt == "--time-unit") {
      once(option);
      o.time_unit = parse_time_unit(value(), "--time-unit");
      o.time_unit_given = true;
    } else if (opt == "--format") {
      once(option);
      const string_view v = value();
      if (v == "text")
        o.format = Format::text;
      else if (v == "json")
        o.format = Format::json;
      else if (v == "ini")
        o.format = Format::ini;
      else
        throw UsageError("--format: '" + qsmf::hal::escape_text(v) + "' is not text, json or ini");
    } else if (opt == "--score") {
      once(option);
      const string_view v = value();
      if (v == "sure")
        o.score = qsmf::tune::Score::sure;
      else if (v == "prediction")
        o.score = qsmf::tune::Score::prediction;
      else
        throw UsageError("--score: '" + qsmf::hal::escape_text(v) + "' is not sure or prediction");
    } else if (opt == "--steps") {
      once(option);
      const string_view v = value();
      if (v == "on" || v == "off")
        o.find_steps = v == "on";
      else
        throw UsageError("--steps: '" + qsmf::hal::escape_text(v) + "' is not on or off");
    } else if (opt == "--objective") {
      once(option);
      const string_view v = value();
      if (v == "value")
        o.objective = qsmf::tune::Objective::value;
      else if (v == "derivative")
        o.objective = qsmf::tune::Objective::derivative;
      else if (v == "both")
        o.objective = qsmf::tune::Objective::both;
      else
        throw UsageError("--objective: '" + qsmf::hal::escape_text(v) +
                         "' is not value, derivative or both");
    } else if (opt == "--config") {
      text(o.config);
    } else if (opt == "--channel") {
      text(o.channel);
    } else if (opt == "--replay") {
      text(o.replay);
    } else if (opt == "--write-config") {
      text(o.write_config);
    } else if (opt == "--candump") {
      text(o.candump);
    } else if (opt == "--dbc") {
      text(o.dbc);
    } else if (opt == "--signal") {
      text(o.signal);
    } else if (opt == "--counter") {
      text(o.counter);
    } else {
      throw UsageError(program::unknown_option(opt));
    }
  }
  // What is missing or does not belong, all in one message.
  std::vector<std::string> missing, misplaced;
  const bool stdin_options = o.csv || o.header || o.column || o.time_column;
  if (o.node_input() && o.dbc_input()) {
    misplaced.push_back("--candump/--dbc/--signal with --config (one input at a time)");
  } else if (o.dbc_input()) {
    if (o.candump.empty()) missing.push_back("--candump LOG");
    if (o.dbc.empty()) missing.push_back("--dbc FILE");
    if (o.signal.empty()) missing.push_back("--signal MESSAGE.SIGNAL");
    if (stdin_options)
      misplaced.push_back("--csv/--header/--column/--time-column (for standard input)");
    for (const auto& [given, name] :
         {std::pair{!o.channel.empty(), "--channel"}, std::pair{!o.replay.empty(), "--replay"},
          std::pair{!o.write_config.empty(), "--write-config"}})
      if (given) misplaced.push_back(std::string(name) + " (needs --config)");
  } else if (o.node_input()) {
    if (o.channel.empty()) missing.push_back("--channel NAME");
    if (o.replay.empty()) missing.push_back("--replay CANDUMP.LOG");
    if (o.T) misplaced.push_back("--T (the channel's T is used)");
    if (stdin_options)
      misplaced.push_back("--csv/--header/--column/--time-column (for standard input)");
    if (o.dbc_range.kind == qsmf::hal::DbcRange::Kind::off)
      misplaced.push_back("--range off (a sensor = dbc channel's range key says it)");
  } else {
    if (!o.counter.empty()) misplaced.push_back("--counter (needs --candump --dbc --signal)");
    if (o.dbc_range.kind == qsmf::hal::DbcRange::Kind::off)
      misplaced.push_back("--range off (needs --candump --dbc --signal)");
    if (!o.T && !o.time_column) missing.push_back("--T SECONDS (or --csv --time-column)");
    for (const auto& [given, name] :
         {std::pair{!o.channel.empty(), "--channel"}, std::pair{!o.replay.empty(), "--replay"},
          std::pair{!o.write_config.empty(), "--write-config"}})
      if (given) misplaced.push_back(std::string(name) + " (needs --config)");
    if (o.column && !o.csv) misplaced.push_back("--column (needs --csv)");
    if (o.header && !o.csv) misplaced.push_back("--header (needs --csv)");
    if (o.time_column && !o.csv) misplaced.push_back("--time-column (needs --csv)");
  }
  if (o.time_unit_given && !o.time_column) {
    misplaced.push_back("--time-unit (needs --time-column)");
  }
  std::string msg;
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  };
  if (!missing.empty()) msg = "missing " + list(missing);
  if (!misplaced.empty())
    msg += (msg.empty() ? "" : "; ") + std::string("not applicable: ") + list(misplaced);
  if (!msg.empty()) throw UsageError(msg + " (see --help)");
  return o;
}

const char* const tune_help_text =
    R"(qsmf-tune: choose qsmf's F and alpha from a noisy recording alone (no truth needed).

Usage:
  qsmf-tune --T SECONDS [--sentinel V]... [--range LO:HI] [--csv --column N|NAME [--header]]
            [--objective value|derivative|both] [--format text|json|ini] < recording
  qsmf-tune --csv --column N|NAME --time-column N|NAME [--time-unit s|ms] [--T SECONDS] ...
  qsmf-tune --config node.conf --channel NAME --replay candump.log [--write-config OUT]
            [--format text|json|ini]
  qsmf-tune --candump LOG --dbc FILE --signal MESSAGE.SIGNAL [--counter SIGNAL] [--T SECONDS]
            [--sentinel V]... [--range LO:HI|off] [--format text|json|ini]

Input (standard input, as qsmf-filter reads it): one number per line; blank lines are skipped;
"nan" and "inf" are skipped and counted (the filter refuses them: its output holds). Any other
text that is not a number stops with its line number and exit status 2.
  --T SECONDS        sampling period, > 0
  --csv              comma-separated input; --column N (from 1, default 1) or NAME (a header
                     name); --header skips a header line when the column is a number
  --time-column N|NAME
                     each line's time stamp (seconds, milliseconds with --time-unit ms, or a
                     clock time hh:mm:ss.fff, as qsmf-filter --time-column reads it): T is the
                     median interval unless --T says otherwise, periods missing in gaps of 1.5 T
                     or more are held, and the intervals' jitter is reported (the tuner scores
                     at one period; qsmf-filter --time-column steps over the measured dt). A
                     time that is not after the one before, or not a time: exit status 2 with
                     its line number
With --config, the channel's raw frames are decoded from a candump -l log through the same HAL
decoder and codec as qsmf-node (encoder counts to velocity or angle, echo times to cm with the
channel's no_echo policy; a missing echo read as 0 or the maximum range is a sentinel, one
configured as no-sample is held), with the channel's T.
  --config FILE      a qsmf-node configuration (boards/linux/qsmf-node.example.conf)
  --channel NAME     its [channel NAME] section
  --replay LOG       the candump log
  --write-config OUT write the configuration to OUT with the channel's F and alpha replaced,
                     every other byte as it was
With --candump, one signal of a candump -l log through a DBC file, decoded and checked as
qsmf-node's sensor = dbc channel does (qsmf-filter --candump --dbc --signal reads the same):
frames of other identifiers skipped, malformed or repeated (--counter) frames rejected and
counted, values outside the signal's [min|max] held, periods lost in counter gaps held.
How many values the range refused goes to standard error (and --range, below, changes it).
  --candump LOG      the candump log
  --dbc FILE         the DBC file that describes the signal
  --signal M.S       MESSAGE.SIGNAL
  --counter SIGNAL   a rolling-counter signal of the same message (optional)
  --T SECONDS        the period to tune at (default: the median interval of the signal's frames)

What is known about the sensor:
  --sentinel V       a value that means "no reading" (an ultrasonic sensor's 0 cm or its
                     maximum range); repeatable. The tuner scores both ways of feeding them
                     (as values, and held: refused like nan) and recommends the better one
                     ("hold_sentinels")
  --range LO:HI      plausible readings; samples outside are taken as impulses. With
                     --candump, the range replaces the signal's [min|max]: values outside
                     are held, as by the printed qsmf-filter command, which carries it
  --range off        with --candump: no range (the DBC's [min|max] is not checked; NaN and
                     infinities are still held)
  --alpha A[,A...]   the alphas to choose from (default 1,1.5,2,3,4,6,8); --alpha 4 tunes F
                     alone (a larger alpha is smoother and overshoots less, see docs/tuning.md)

What to minimise:
  --objective value  (default) the error of x1, the filtered value
  --objective derivative
                     the error of x2, the filtered derivative (a velocity from an angle or
                     encoder counts): a much lower F than the value's; it also chooses the
                     velocity estimator, qsmf's x2, the velocity stage (a Kalman filter on
                     x1) and its ratio (qsmf-filter --velocity-stage, docs/velocity.md) or
                     the gated stage (a Kalman filter on the samples near x1; qsmf-filter
                     --gated-stage R --gate G, docs/tuning.md; a node's velocity = gated, but
                     not on a fixed-point channel nor with T = from-timestamps)
  --objective both   one (F, alpha) that keeps x1 and x2 each close to its own best; where none
                     does, it says so and gives each objective's own choice too

Output:
  --format text      (default) the choice, the diagnostics, a ready qsmf-filter command
  --format json      one JSON object: "F", "alpha", "T", "hold_sentinels" (with --sentinel),
                     "objective", "expected_rmse" (x1), "expected_rmse_x2", "expected_lag_s",
                     "both" (with --objective both), "velocity" (with --objective
                     derivative), "qsmf_filter_args" (the qsmf-filter options of the
                     choice), "diagnostics", "warnings"
  --format ini       the F, alpha and T lines of a qsmf-node [channel] section
  --score sure|prediction
                     the criterion (default sure, Stein's unbiased risk estimate, and for x2 a
                     reference of the readings around each sample; prediction, the one-step
                     prediction error for x1 and the 30-step one for x2, is kept for
                     comparison, docs/tuning.md)
  --steps on|off     on (default): a jump of many noise deviations within a sample or a few,
                     flat either side, is a step, not a velocity: taken out of x2's
                     reference (the diagnostics' "steps" counts them, a warning says so);
                     off: every jump is motion (real moves made within 4 samples)

  --help, -h         this text
  --version          the version (and the git revision it was built from)

Exit status: 0 tuned (warnings, if any, are in the output), 1 an I/O error, 2 bad options or
input (the message names the line or the option and why).
The method, its assumptions and its failure modes: docs/tuning.md.
)";

}  // namespace qsmf::cli
