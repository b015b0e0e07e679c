#include "options.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

#include "program.hpp"
#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/registry/params.hpp"
#include "qsmf/sim/recording.hpp"

namespace qsmf::cli {

const Number& Options::param(std::string_view n) const {
  static const Number none;
  const auto it = params.find(n);
  return it == params.end() ? none : it->second;
}

namespace {

using std::string_view;

// "a, b and c" (or "a, b or c"), for the messages that list choices or parameters.
std::string listed(const std::vector<std::string>& items, const char* last) {
  std::string t;
  for (std::size_t i = 0; i < items.size(); ++i)
    t += (i == 0 ? "" : i + 1 == items.size() ? std::string(" ") + last + " " : ", ") + items[i];
  return t;
}

// The registry entry (a kind or a number type) named v, or a usage error listing the choices.
template <class T, std::size_t N>
T parse_named(const std::array<T, N>& all, string_view v, const char* option, const char* what) {
  std::vector<std::string> names;
  for (T x : all) {
    if (v == registry::name(x)) return x;
    names.emplace_back(registry::name(x));
  }
  throw UsageError(std::string(option) + ": unknown " + what + " '" + hal::escape_text(v) +
                   "' (choose " + listed(names, "or") + ")");
}

// The registry parameter that --option names, if any.
const registry::ParamInfo* param_of_option(string_view option) {
  for (FilterKind k : registry::all_kinds)
    for (const registry::ParamInfo& p : registry::params(k))
      if (option == registry::option_name(p)) return &p;
  return nullptr;
}

// The kinds that have the parameter, for "it is for ..." messages.
std::string kinds_with(const char* param) {
  std::vector<std::string> ks;
  for (FilterKind k : registry::all_kinds)
    for (const registry::ParamInfo& p : registry::params(k))
      if (std::string_view(p.name) == param) ks.push_back(registry::name(k));
  return listed(ks, "and");
}

}  // namespace

qsmf::sim::TimeUnit parse_time_unit(string_view v, const char* option) {
  if (v == "s") return qsmf::sim::TimeUnit::s;
  if (v == "ms") return qsmf::sim::TimeUnit::ms;
  throw UsageError(std::string(option) + ": '" + hal::escape_text(v) + "' is not s or ms");
}

namespace {

void set_number(Number& n, string_view option, string_view v) {
  if (n.given) throw UsageError(std::string(option) + " is given twice");
  const auto x = qsmf::sim::read_double(v);
  if (!x) throw UsageError(std::string(option) + ": '" + hal::escape_text(v) + "' is not a number");
  n.given = true;
  n.text = std::string(v);
  n.value = *x;
}

long long parse_count(string_view option, string_view v) {
  if (v.empty() || v.size() > 9)
    throw UsageError(std::string(option) + ": '" + hal::escape_text(v) +
                     "' is not a whole number from 1 to 999999999");
  long long n = 0;
  for (char ch : v) {
    if (ch < '0' || ch > '9')
      throw UsageError(std::string(option) + ": '" + hal::escape_text(v) +
                       "' is not a whole number from 1 to 999999999");
    n = n * 10 + (ch - '0');
  }
  return n;
}

// --candump, --dbc, --signal: a signal from a log, not lines from standard input (and the
// checks of --time-column, which is the other source of time stamps).
void check_dbc_input(const Options& o) {
  const bool any = o.candump || o.dbc || o.signal;
  if (any && !(o.candump && o.dbc && o.signal)) {
    std::string missing;
    for (const auto& [given, option] : {std::pair{o.candump.has_value(), "--candump LOG"},
                                        std::pair{o.dbc.has_value(), "--dbc FILE"},
                                        std::pair{o.signal.has_value(), "--signal MESSAGE.SIGNAL"}})
      if (!given) missing += std::string(missing.empty() ? "" : " and ") + option;
    throw UsageError("--candump, --dbc and --signal go together: missing " + missing);
  }
  if (o.counter && !any) throw UsageError("--counter needs --candump, --dbc and --signal");
  if (o.range && !any)
    throw UsageError(
        "--range needs --candump, --dbc and --signal (it replaces the signal's [min|max])");
  if (any) {
    for (const auto& [given, option] : {std::pair{o.csv, "--csv"}, std::pair{o.header, "--header"},
                                        std::pair{o.column.has_value(), "--column"},
                                        std::pair{o.time_column.has_value(), "--time-column"}})
      if (given)
        throw UsageError(std::string(option) +
                         " does not apply to --candump (the input is a candump log)");
  }
  if (o.time_unit_given && !o.time_column) throw UsageError("--time-unit needs --time-column");
  if (o.time_column && !o.csv) throw UsageError("--time-column needs --csv");
  if (!o.T_from_timestamps && !o.time_column) return;
  if (o.T_from_timestamps && !any && !o.time_column)
    throw UsageError(
        "--T from-timestamps needs --candump or --csv --time-column (the time stamps are the "
        "input's)");
  // Only the float sliding mode filters and the Kalman filter take a step over dt; the others
  // have a fixed period.
  const char* what = o.time_column ? "--time-column" : "--T from-timestamps";
  if ((o.filter != FilterKind::qsmf && o.filter != FilterKind::esds_be &&
       o.filter != FilterKind::kalman && o.filter != FilterKind::velocity_stage &&
       o.filter != FilterKind::auto_) ||
      (o.type != SampleType::f64 && o.type != SampleType::f32))
    throw UsageError(std::string(what) +
                     " needs --filter qsmf, esds-be, kalman, velocity-stage or auto with --type "
                     "double or float (--filter " +
                     registry::name(o.filter) + " --type " + registry::name(o.type) +
                     " has a fixed period)");
}

// Options that configure one filter only (the registry says which), and every parameter a
// filter needs and has no default for.
void check_applies(const Options& o) {
  const FilterKind k = o.filter;
  const auto ps = registry::params(k);
  auto has = [&](std::string_view n) {
    for (const registry::ParamInfo& p : ps)
      if (n == p.name) return true;
    return false;
  };
  for (const auto& [n, given] : o.params) {
    if (!given.given || has(n)) continue;
    std::string why = n != "alpha"               ? ""
                      : k == FilterKind::esds_be ? "; esds-be is alpha = 1"
                      : k == FilterKind::esds_euler || k == FilterKind::esds_rk4
                          ? "; ESDS (1) has no alpha"
                          : "";
    if (k == FilterKind::auto_ && n == "F")
      why = "; auto chooses F: its first F is --F-start, its range --F-min and --F-max";
    throw UsageError(registry::option_name(n) + " does not apply to --filter " + registry::name(k) +
                     " (it is for " + kinds_with(n.c_str()) + why + ")");
  }

  // Every missing parameter in one message, in the registry's order (T is last among the ones
  // without a default in every kind).
  std::vector<std::string> missing;
  for (const registry::ParamInfo& p : ps) {
    if (p.has_default || o.param(p.name).given) continue;
    if (std::string_view(p.name) == "T" && (o.T_from_timestamps || o.time_column)) continue;
    if (k == FilterKind::auto_ && !o.param("F_min").given && !o.param("F_max").given &&
        (std::string_view(p.name) == "F_min" || std::string_view(p.name) == "F_max"))
      continue;  // the range qsmf-tune would search on the input
    missing.push_back(registry::option_name(p) + " (" + p.what + ")");
  }
  if (!missing.empty())
    throw UsageError(std::string("--filter ") + registry::name(k) + " needs " +
                     listed(missing, "and"));
  if (o.trace_params && k != FilterKind::auto_)
    throw UsageError("--trace-params needs --F auto (it writes the F the filter chooses)");
  if (o.v0.given && !o.x0.given) throw UsageError("--v0 needs --x0 (the state is set as a whole)");
  // The filters would quietly replace a non-finite state by 0; say so instead.
  for (const auto& [n, option] : {std::pair{&o.x0, "--x0"}, std::pair{&o.v0, "--v0"}})
    if (n->given && !std::isfinite(n->value))
      throw UsageError(std::string(option) + " " + n->text +
                       ": the initial state must be a finite number");
  check_dbc_input(o);
  if (o.column && !o.csv) throw UsageError("--column needs --csv");
  if (o.header && !o.csv) throw UsageError("--header needs --csv");
}

}  // namespace

Options parse_options(int argc, const char* const* argv) {
  Options o;
  bool filter_given = false, type_given = false, csv_given = false, header_given = false;
  bool F_auto = false, alpha_auto = false;
  for (int i = 1; i < argc; ++i) {
    string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      o.help = true;
      return o;
    }
    if (arg == "--version") {
      o.version = true;
      return o;
    }
    if (arg.size() < 3 || arg.substr(0, 2) != "--")
      throw UsageError("unexpected argument '" + hal::escape_text(arg) +
                       "' (the input is read from standard input; see --help)");
    // --name value or --name=value
    string_view opt = arg;
    std::optional<string_view> inline_value;
    if (const std::size_t eq = arg.find('='); eq != string_view::npos) {
      opt = arg.substr(0, eq);
      inline_value = arg.substr(eq + 1);
    }
    const std::string option(opt);
    auto flag = [&](bool& seen, bool& target) {
      if (inline_value) throw UsageError(option + " takes no value");
      if (seen) throw UsageError(option + " is given twice");
      seen = true;
      target = true;
    };
    auto value = [&]() -> string_view {
      if (inline_value) return *inline_value;
      if (i + 1 >= argc) throw UsageError(program::missing_value(option));
      return argv[++i];
    };
    auto peek_value = [&]() -> string_view {
      if (inline_value) return *inline_value;
      return i + 1 < argc ? string_view(argv[i + 1]) : string_view();
    };
    if (opt == "--csv")
      flag(csv_given, o.csv);
    else if (opt == "--header")
      flag(header_given, o.header);
    else if (opt == "--T") {
      const string_view v = value();
      if (v == "from-timestamps") {
        if (o.T_from_timestamps || o.param("T").given) throw UsageError("--T is given twice");
        o.T_from_timestamps = true;
      } else {
        if (o.T_from_timestamps) throw UsageError("--T is given twice");
        set_number(o.params["T"], opt, v);
      }
    } else if (opt == "--F" && peek_value() == "auto") {
      // --F auto: kind auto, whose F is its own; --filter may say auto too, nothing else.
      if (F_auto || o.param("F").given) throw UsageError("--F is given twice");
      value();
      F_auto = true;
    } else if (opt == "--alpha" && peek_value() == "auto") {
      // --alpha auto: kind auto's adapt_alpha, alpha then starting at its default.
      Number& n = o.params["adapt_alpha"];
      if (n.given) throw UsageError("--alpha auto and --adapt-alpha are the same choice: give one");
      value();
      n = Number{true, "yes", 1.0};
      alpha_auto = true;
    } else if (const registry::ParamInfo* p = param_of_option(opt)) {
      if (opt == "--F" && F_auto) throw UsageError("--F is given twice");
      Number& n = o.params[p->name];
      if (registry::choice_count(*p) > 0) {  // a choice: one of its names
        if (n.given) throw UsageError(option + " is given twice");
        const string_view v = value();
        const double c = registry::choice_value(*p, v);
        if (c < 0)
          throw UsageError(option + ": '" + hal::escape_text(v) + "' is not " +
                           registry::choice_list(*p));
        n = Number{true, std::string(v), c};
      } else if (p->integer) {
        if (n.given) throw UsageError(option + " is given twice");
        const string_view v = value();
        n.value = double(parse_count(opt, v));
        n.text = std::string(v);
        n.given = true;
      } else {
        set_number(n, opt, value());
      }
    } else if (opt == "--candump" || opt == "--dbc" || opt == "--signal" || opt == "--counter") {
      std::optional<std::string>& slot = opt == "--candump"  ? o.candump
                                         : opt == "--dbc"    ? o.dbc
                                         : opt == "--signal" ? o.signal
                                                             : o.counter;
      if (slot) throw UsageError(option + " is given twice");
      const string_view v = value();
      if (v.empty()) throw UsageError(program::missing_value(option));
      slot = std::string(v);
    } else if (opt == "--range") {
      if (o.range) throw UsageError("--range is given twice");
      const string_view v = value();
      std::string why;
      if (!hal::parse_range(v, o.dbc_range, why)) throw UsageError("--range: " + why);
      o.range = std::string(v);
    } else if (opt == "--x0")
      set_number(o.x0, opt, value());
    else if (opt == "--v0")
      set_number(o.v0, opt, value());
    else if (opt == "--velocity-stage")
      set_number(o.velocity_stage, opt, value());
    else if (opt == "--gated-stage")
      set_number(o.gated_stage, opt, value());
    else if (opt == "--filter") {
      if (filter_given) throw UsageError("--filter is given twice");
      filter_given = true;
      o.filter = parse_named(registry::all_kinds, value(), "--filter", "filter");
    } else if (opt == "--type") {
      if (type_given) throw UsageError("--type is given twice");
      type_given = true;
      o.type = parse_named(registry::all_types, value(), "--type", "type");
    } else if (opt == "--column") {
      if (o.column) throw UsageError("--column is given twice");
      const string_view v = value();
      if (v.empty()) throw UsageError(program::missing_value(option));
      o.column = std::string(v);
    } else if (opt == "--time-column") {
      if (o.time_column) throw UsageError("--time-column is given twice");
      const string_view v = value();
      if (v.empty()) throw UsageError(program::missing_value(option));
      o.time_column = std::string(v);
    } else if (opt == "--trace-params") {
      if (o.trace_params) throw UsageError("--trace-params is given twice");
      const string_view v = value();
      if (v.empty()) throw UsageError(program::missing_value(option));
      o.trace_params = std::string(v);
    } else if (opt == "--time-unit") {
      if (o.time_unit_given) throw UsageError("--time-unit is given twice");
      o.time_unit_given = true;
      o.time_unit = parse_time_unit(value(), "--time-unit");
    } else {
      throw UsageError(program::unknown_option(option));
    }
  }
  if (o.velocity_stage.given && o.gated_stage.given)
    throw UsageError("--velocity-stage and --gated-stage are two velocities: give one");
  if (o.gated_stage.given) {
    if (o.filter != FilterKind::qsmf)
      throw UsageError(std::string("--gated-stage needs --filter qsmf (the gate is around qsmf's "
                                   "x1), not --filter ") +
                       registry::name(o.filter));
    if (o.param("ratio").given)
      throw UsageError("--gated-stage RATIO and --ratio are the same parameter: give one");
    o.filter = FilterKind::gated_stage;
    o.params["ratio"] = o.gated_stage;
  }
  if (o.velocity_stage.given) {
    if (o.filter != FilterKind::qsmf)
      throw UsageError(std::string("--velocity-stage needs --filter qsmf (the Kalman filter runs "
                                   "on qsmf's x1), not --filter ") +
                       registry::name(o.filter));
    if (o.param("ratio").given)
      throw UsageError("--velocity-stage RATIO and --ratio are the same parameter: give one");
    o.filter = FilterKind::velocity_stage;
    o.params["ratio"] = o.velocity_stage;
  }
  if (F_auto) {
    if (filter_given && o.filter != FilterKind::auto_)
      throw UsageError(
          std::string("--F auto is --filter auto (qsmf choosing its own F), not --filter ") +
          registry::name(o.filter));
    o.filter = FilterKind::auto_;
  }
  if (alpha_auto && o.filter != FilterKind::auto_)
    throw UsageError("--alpha auto needs --F auto (alpha is chosen beside F)");
  if (o.filter == FilterKind::auto_ && alpha_auto && o.param("alpha").given)
    throw UsageError("--alpha is given twice");
  check_applies(o);
  if (o.filter == FilterKind::auto_ && !o.param("F_min").given) o.F_range_from_input = true;
  // With time stamps and no --T, the nominal period is their median interval.
  if (o.time_column && !o.param("T").given) o.T_from_timestamps = true;
  return o;
}

const char* const help_text =
    R"(qsmf-filter: filter a signal, one sample per line, with the realtime quadratic sliding mode
filter (Jin, Kikuuwe and Yamamoto, algorithm (21)) or one of its comparators.

Usage:
  qsmf-filter --F F --alpha ALPHA --T T [options] < input > output
  qsmf-filter --filter esds-be --F F --T T [options] < input > output
  qsmf-filter --filter butterworth --cutoff HZ --T T [options] < input > output
  qsmf-filter --filter median --window N --T T [options] < input > output
  qsmf-filter --filter one-euro --T T [--min-cutoff HZ --beta B --d-cutoff HZ] < input > output
  qsmf-filter --filter kalman --ratio R --T T [options] < input > output
  qsmf-filter --F F --alpha ALPHA --T T --velocity-stage RATIO [options] < input > output
  qsmf-filter --F F --alpha ALPHA --T T --gated-stage RATIO --gate G [options] < input > output
  qsmf-filter --F auto [--alpha A|auto] --T T [--F-min LO --F-max HI] [--objective value|derivative]
              [--trace-params FILE] [options] < input > output
  qsmf-filter --candump LOG --dbc FILE --signal MESSAGE.SIGNAL [--counter C] [--range LO:HI|off]
              [filter options] > output

Input: one number per line on standard input (surrounding spaces and tabs are ignored, blank
lines are skipped). "nan" and "inf" are read as numbers and refused by the filter: the output
holds its last value, and a summary "N samples rejected" goes to standard error at the end.
Anything else that is not a whole number ("abc", "1.2.3", "5 6") stops the program with the
line number and exit status 2. Numbers are read in the "C" locale ('.' is the decimal point).

Output: one line "x1 x2" per input sample: x1 the filtered value, x2 its filtered derivative
(per second), printed so that reading them back gives the same bits: %.17g for double, %.9g for
float, and for the fixed-point types the exact decimal value of the raw sample.

Filter:
  --filter NAME     qsmf (default): algorithm (21), needs --F, --alpha, --T
                    esds-be: (21) with alpha = 1, i.e. algorithm (22); needs --F, --T
                    esds-euler: ESDS (1) integrated with forward Euler (the chattering
                                baseline the paper improves on); needs --F, --T
                    esds-rk4: ESDS (1) integrated with classical Runge-Kutta 4 (Emaru's
                              original integrator; chatters too); needs --F, --T
                    butterworth: 2nd-order Butterworth low-pass (bilinear, pre-warped);
                                 needs --cutoff, --T
                    median: causal running median of the last N samples; needs --window, --T
                    one-euro: the 1-euro filter (Casiez et al. 2012); needs --T
                    kalman: the constant-velocity Kalman filter in steady state (the alpha-beta
                            tracker with Kalata's gains); needs --ratio, --T
                    velocity-stage: qsmf, then the kalman filter on qsmf's x1: x1 is qsmf's,
                            x2 the Kalman filter's velocity; needs --F, --alpha, --ratio, --T
                            (what --velocity-stage RATIO with qsmf's options gives)
                    gated-stage: qsmf, and the kalman filter on the input samples within
                            --gate of qsmf's x1, coasting through the others: x1 is qsmf's,
                            x2 the Kalman filter's velocity; needs --F, --alpha, --ratio,
                            --gate, --T (what --gated-stage RATIO --gate G with qsmf's options
                            gives); a fixed period (no time stamps)
                    auto (or --F auto): qsmf choosing and re-choosing its own F while it runs
                            (qsmf::AutoFilter, 8 candidates); needs --T. Its options:
                            --F-min LO --F-max HI  the range F may take; without them, the range
                                qsmf-tune would search on this input (the input is then read
                                whole first; give them to filter a stream)
                            --F-start F  the first F (default: 7/8 of the way up the range, log scale)
                            --alpha A    alpha (default 4); --alpha auto chooses it too, from
                                4 by factors of 2 within [1, 8] (the same as --adapt-alpha
                                yes; default no)
                            --objective value|derivative  the error its scores estimate, of x1
                                (default) or of x2 (judged against later readings, so its
                                scores lag the input by about 10 blocks of readings)
                            --ladder R   the candidates' step in F (default 4)
                            --search auto|hill|ladder  how the candidates are chosen: two lanes
                                beside the live F that climb towards the better one (hill: the
                                objective value, a fixed alpha), the ladder of 8 taken in turns,
                                or auto (default): hill where it can, else the ladder
                                (docs/tuning.md "Self-tuning")
                            --memory-s S the scores' time constant in s (default 10, >= 8 T)
                            --margin M   how much better a candidate must score to take over
                                (default 0.05)
                            --trace-params FILE  one line "t F alpha" for the start and for each
                                switch: t in s (the sample's time stamp, or its index times T)
                  x2 is each filter's derivative: the sliding mode filters' and the Kalman
                  filter's velocity state x2; for butterworth, median and one-euro the
                  backward difference of the output, (x1(k) - x1(k-1)) / T.
  --F F             acceleration bound of the sliding mode, input units per s^2, > 0
                    (qsmf, esds-be, esds-euler, esds-rk4)
  --alpha ALPHA     gain on the attracting side of the sliding surface, >= 1
  --T T             sampling period in s, > 0
  --cutoff HZ       butterworth cutoff frequency in Hz, below the Nyquist frequency 1/(2T)
  --window N        median window, odd, 1 to 4095
  --min-cutoff HZ   one-euro minimum cutoff in Hz (default 1)
  --beta B          one-euro speed coefficient, >= 0 (default 0)
  --d-cutoff HZ     one-euro cutoff of the derivative in Hz (default 1)
  --ratio R         kalman, velocity-stage, gated-stage: sigma_a / sigma_n in 1/s^2, the white
                    acceleration's standard deviation over the measurement noise's; R T^2 is
                    Kalata's tracking index (1e-20 to 1000). Larger follows faster, smaller
                    smooths more
  --velocity-stage R  with qsmf: print as x2 the velocity of a constant-velocity Kalman filter
                    (--ratio R) run on qsmf's x1 instead of qsmf's own x2; x1 is unchanged.
                    Better where the bad samples are refused or removed by qsmf and the rest is
                    noise (docs/velocity.md)
  --gated-stage R   with qsmf and --gate G: print as x2 the velocity of a constant-velocity
                    Kalman filter (--ratio R) fed only the input samples u with |u - x1| <= G
                    and coasting through the others; x1 is unchanged. Better where impulses
                    (false echoes, spikes, bursts) cannot be told by their value
                    (docs/tuning.md, "The gated stage"); qsmf-tune --objective derivative
                    chooses it by its score
  --gate G          gated-stage: the gate in input units, > 0
  --type TYPE       number type of the filter: double (default), float, or the fixed-point
                    formats q16_16, q8_24, q24_8 (32-bit) and q1_15 (16-bit, [-1, 1))
                    (Q<integer bits, fraction bits>: samples are
                    rounded to the format and saturate at its range; a summary of clamped
                    samples and saturated steps goes to standard error). Fixed point is
                    available for qsmf, esds-be, butterworth and median.

Initial state:
  (default)         the filter starts at the first sample the filter accepts, with zero
                    derivative (reset(u0)); that sample's output is (u0, 0)
  --x0 X [--v0 V]   the filter starts at x1 = X, x2 = V (V defaults to 0) before the first
                    sample; --x0 0 --v0 0 starts at rest at zero, as in the paper

CSV input:
  --csv             the input is comma-separated; the output is "x1,x2" per line
  --column N        the column to filter, counted from 1 (default 1)
  --column NAME     the column whose header is NAME: the first line is the header, and the
                    output starts with the header line "x1,x2"
  --header          with a numbered column: the first line is a header; skip it (and print
                    the header "x1,x2")
  --time-column N|NAME
                    the column of each line's time stamp: the filter steps over the measured
                    interval since the last sample it took (qsmf and esds-be, double or float;
                    --T is the nominal period that validates the parameters; without it, or
                    with --T from-timestamps, the median interval, the input then read whole
                    first).
                    A time is a number of seconds, or of milliseconds with --time-unit ms, or a
                    clock time hh:mm:ss.fff (a day's wrap past midnight is followed). A time
                    that is not after the one before, or not a time, stops with its line number
                    and exit status 2
  --time-unit s|ms  the unit of numeric time stamps (default s)

A DBC signal from a candump log (instead of standard input):
  --candump LOG     a log as `candump -l` writes it (classic and CAN FD frames)
  --dbc FILE        the DBC file that describes the bus
  --signal M.S      the signal S of message M: only frames of M's identifier are decoded
                    (for a multiplexed signal, only those whose multiplexor selects it);
                    the output is one line "t u x1 x2" per such frame: t the log's time
                    stamp, u the decoded physical value
  --counter C       a rolling counter signal of M: repeated values are rejected, gaps
                    counted as lost frames
  --range LO:HI     check the values against [LO, HI] instead of the signal's [min|max]
                    (finite, LO < HI; met within half a raw step, as the DBC's range is)
  --range off       no range check: every finite value is taken (for a DBC whose range is
                    wrong, e.g. a signed signal declared [0|127.5])
  --T from-timestamps  step the filter over the log's time stamps (dt since the last
                    accepted sample; qsmf, esds-be, kalman and velocity-stage, double or
                    float); the median interval is the nominal T that validates the parameters
                    (also with --time-column)
                  A value that is NaN, infinite or outside the signal's [min|max] (or
                  --range) is refused (the output holds). Every frame read is counted, and
                  the counts (other identifiers, rejected by reason, not selected, lost,
                  refused for range) go to standard error.
                  An unreadable log line or DBC line stops with FILE:LINE and exit status 2.

  --help, -h        this text
  --version         the version (and the git revision it was built from)

Options take their value as "--F 200" or "--F=200"; each may be given once.

Exit status: 0 on success (also when samples were rejected, see the summary on standard error),
2 for a bad option, an invalid parameter or a line that is not a number, 1 if writing the
output failed.

Example (the README's first command; a noisy step with impulses):
  qsmf-filter --F 200 --alpha 4 --T 0.001 < tools/qsmf-filter/example.txt
)";

}  // namespace qsmf::cli
