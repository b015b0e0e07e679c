// The browser playground's module (embind): the library's own readers, filters and tuner on
// arrays, so that what the page plots is what qsmf-filter and qsmf-tune give for the same input.
//   readSamples(args, text)  qsmf-filter's option parser and line reader (--csv, --column,
//                            --time-column, ...) on a recording's text: {values, times, error}
//                            (times, in seconds, with --time-column only)
//   dbcSignals(name, text)   the DBC's MESSAGE.SIGNAL names: {signals, error}
//   readCandump(args, logText, dbcText)
//                            a candump -l log's samples of --signal as qsmf-filter --candump
//                            --dbc reads them (qsmf/hal/host/dbc_log.hpp): {values (NaN where
//                            refused), micros (since the first sample), T (the median interval),
//                            tuneValues (qsmf-tune's: lost periods held as NaN), counts, error}
//   filter(args, u, clock)   the filter qsmf-filter builds from the same command line, stepped
//                            over the array with the registry's start rule: {x1, x2, rejected,
//                            error}; args is a qsmf-filter command line without the program name;
//                            with --time-column or --candump --T from-timestamps the filter steps
//                            over clock = {t, perSecond, nominalT} as qsmf-filter does
//   tune(u, T, sentinels, range, objective)  qsmf::tune, its result as qsmf-tune --format json
//                            prints it
//   tuneTimed(t, u, T, sentinels, range, objective)  the same from time stamps (T null: their
//                            median interval), as qsmf-tune --time-column
//   kinds()                  the registry's kinds and their parameters, as JSON, for the controls
// Errors are the tools' own messages, returned (never thrown into JavaScript).
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dbc_range_note.hpp"
#include "filter_runner.hpp"
#include "input_lines.hpp"
#include "options.hpp"
#include "program.hpp"
#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/dbc_log.hpp"
#include "qsmf/registry/kinds.hpp"
#include "qsmf/registry/params.hpp"
#include "qsmf/sim/recording.hpp"
#include "qsmf/tune/format.hpp"
#include "qsmf/tune/timestamps.hpp"
#include "qsmf/tune/tune.hpp"
#include "step_clock.hpp"

namespace {

using emscripten::val;

std::vector<std::string> strings_of(const val& a) {
  return emscripten::vecFromJSArray<std::string>(a);
}

qsmf::cli::Options options_of(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"qsmf-filter"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  return qsmf::cli::parse_options(int(argv.size()), argv.data());
}

val float64_array(const std::vector<double>& v) {
  // new Float64Array(view) copies: the view would die with v.
  return val::global("Float64Array").new_(emscripten::typed_memory_view(v.size(), v.data()));
}

val result_error(const std::string& message) {
  val r = val::object();
  r.set("error", message);
  return r;
}

// The samples qsmf-filter reads from this text with these options, as doubles.
val read_samples(const val& args_in, const std::string& text) {
  std::vector<double> values, times;
  try {
    const qsmf::cli::Options o = options_of(strings_of(args_in));
    qsmf::cli::InputLines input(o);
    size_t b = 0;
    while (b < text.size()) {
      size_t e = text.find('\n', b);
      if (e == std::string::npos) e = text.size();
      std::string_view line(text.data() + b, e - b);
      b = e + 1;
      const qsmf::cli::InputLines::Line l = input.read(line);
      if (l.kind != qsmf::cli::InputLines::Kind::sample) continue;
      // The time before the number, as qsmf-filter reads a line (its message comes first).
      if (o.time_column) times.push_back(input.time_of(l));
      const std::optional<double> x = qsmf::sim::read_double(l.sample);
      if (!x) return result_error("qsmf-filter: " + input.not_a_number(l.sample));
      values.push_back(*x);
    }
    if (input.header_missing())
      return result_error("qsmf-filter: " + input.header_missing_message());
  } catch (const qsmf::cli::UsageError& e) {
    return result_error(std::string("qsmf-filter: ") + e.what());
  }
  val r = val::object();
  r.set("values", float64_array(values));
  if (!times.empty()) r.set("times", float64_array(times));
  r.set("error", std::string());
  return r;
}

// Files the library's readers open by name (the candump log, the DBC) are written into the
// module's in-memory file system under the names the user's files have, so that the messages
// name them as qsmf-filter run in their directory does; removed once read.
class MemoryFile {
 public:
  MemoryFile(const std::string& name, const std::string& text) : name_(name) {
    std::ofstream(name_, std::ios::binary).write(text.data(), std::streamsize(text.size()));
  }
  ~MemoryFile() { std::remove(name_.c_str()); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

 private:
  std::string name_;
};

val dbc_signals(const std::string& name, const std::string& text) {
  qsmf::hal::Dbc dbc;
  std::string error;
  if (!qsmf::hal::parse_dbc(text, name, dbc, error)) return result_error("qsmf-filter: " + error);
  std::string names;  // one MESSAGE.SIGNAL a line, in the file's order
  for (const qsmf::hal::DbcMessage& m : dbc.messages)
    for (const qsmf::hal::DbcSignalDef& sg : m.signals) names += m.name + "." + sg.name + "\n";
  val r = val::object();
  r.set("signals", names);
  r.set("error", std::string());
  return r;
}

// The samples qsmf-filter --candump LOG --dbc FILE --signal M.S (args) filters (dbc_run.cpp),
// and the ones qsmf-tune tunes from the same options (tune_input.cpp's read_dbc_signal: the
// periods lost in rolling-counter gaps held as NaN). A log that stops at a bad line is refused
// whole here (qsmf-filter writes the samples before it, then stops with the same message).
val read_candump(const val& args_in, const std::string& log_text, const std::string& dbc_text) {
  std::vector<qsmf::hal::DbcLogSample> samples;
  qsmf::hal::DbcLogCounts counts;
  std::string error, signal;
  qsmf::hal::DbcRange::Kind dbc_range_kind{};
  try {
    const qsmf::cli::Options o = options_of(strings_of(args_in));
    if (!o.candump)
      return result_error("qsmf-filter: the playground's candump reader needs --candump");
    const MemoryFile log(*o.candump, log_text);
    const MemoryFile dbc(*o.dbc, dbc_text);
    if (!qsmf::hal::load_dbc_samples(*o.candump, *o.dbc, *o.signal,
                                     o.counter.value_or(std::string()), o.dbc_range, samples,
                                     counts, error))
      return result_error("qsmf-filter: " + error);
    signal = *o.signal;
    dbc_range_kind = o.dbc_range.kind;
  } catch (const qsmf::cli::UsageError& e) {
    return result_error(std::string("qsmf-filter: ") + e.what());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values, micros, tune_values;
  for (const qsmf::hal::DbcLogSample& s : samples) {
    values.push_back(s.refused ? nan : s.value);
    // Whole microseconds since the first sample, exact in a double, so that the difference of
    // two is qsmf-filter's integer interval exactly.
    micros.push_back(double(s.micros_since(samples.front())));
    for (uint32_t j = 0; j < s.lost; ++j) tune_values.push_back(nan);
    tune_values.push_back(s.refused ? nan : s.value);
  }
  val r = val::object();
  r.set("values", float64_array(values));
  r.set("micros", float64_array(micros));
  r.set("tuneValues", float64_array(tune_values));
  r.set("T", qsmf::hal::median_interval(samples));
  std::string counts_text = qsmf::hal::describe(counts);
  const std::string note = qsmf::cli::dbc_range_note(counts, signal, dbc_range_kind);
  if (!note.empty()) counts_text += "\n" + note;
  r.set("counts", counts_text);
  r.set("error", std::string());
  return r;
}

// With time stamps, qsmf-filter's clock (step_clock.hpp): t counts perSecond ticks a second,
// seconds for a CSV's time column, whole microseconds for a log.
void run_timed(qsmf::registry::AnyFilter& f, const std::vector<double>& u,
               const std::vector<double>& t, double per_second, double* x1, double* x2) {
  qsmf::cli::StepClock clock(per_second);
  for (size_t k = 0; k < u.size(); ++k) {
    const double dt = clock.dt(t[k]);
    const bool with_dt = dt != 0 && f.takes_dt();
    const uint64_t before = f.counts().rejected;
    f.run(&u[k], with_dt ? &dt : nullptr, &x1[k], &x2[k], 1);
    if (f.counts().rejected == before) clock.taken(t[k]);
  }
}

val filter(const val& args_in, const val& u_in, const val& clock) {
  const std::vector<double> u = emscripten::convertJSArrayToNumberVector<double>(u_in);
  std::vector<double> x1(u.size()), x2(u.size());
  uint64_t rejected = 0;
  try {
    qsmf::cli::Options o = options_of(strings_of(args_in));
    if (o.type != qsmf::cli::SampleType::f64)
      return result_error("qsmf-filter: the playground filters in double (--type double)");
    const bool timed = o.time_column || (o.candump && o.T_from_timestamps);
    if (timed && (clock.isNull() || clock.isUndefined()))
      return result_error("qsmf-filter: the playground has no time stamps for this command line");
    if (o.T_from_timestamps) {  // the nominal T qsmf-filter takes from the time stamps
      const double T = clock["nominalT"].as<double>();
      if (!(T > 0))
        throw qsmf::cli::UsageError(
            "--T from-timestamps: fewer than two samples at different "
            "times, so no period to take");
      qsmf::cli::Number& nominal = o.params["T"];
      nominal.given = true;
      nominal.value = T;
      nominal.text.clear();
      qsmf::sim::append_number(nominal.text, T);
    }
    const auto f = qsmf::cli::make_filter(o);
    if (timed) {
      const std::vector<double> t = emscripten::convertJSArrayToNumberVector<double>(clock["t"]);
      if (t.size() != u.size())
        return result_error(
            "qsmf-filter: the playground's time stamps and samples differ in number");
      run_timed(*f, u, t, clock["perSecond"].as<double>(), x1.data(), x2.data());
    } else {
      f->run(u.data(), nullptr, x1.data(), x2.data(), u.size());
    }
    rejected = f->counts().rejected;
  } catch (const qsmf::cli::UsageError& e) {
    return result_error(std::string("qsmf-filter: ") + e.what());
  }
  val r = val::object();
  r.set("x1", float64_array(x1));
  r.set("x2", float64_array(x2));
  r.set("rejected", double(rejected));
  r.set("error", std::string());
  return r;
}

// qsmf-tune's options from the page's fields: --sentinel values, --range LO:HI (null: none) and
// --objective; false with the message qsmf-tune gives for an objective it does not know.
bool tune_options(const val& sentinels, const val& range, const std::string& objective,
                  qsmf::tune::Options& o, std::string& error) {
  o.sentinels = emscripten::convertJSArrayToNumberVector<double>(sentinels);
  if (!range.isNull() && !range.isUndefined()) {
    const std::vector<double> lh = emscripten::convertJSArrayToNumberVector<double>(range);
    if (lh.size() == 2) o.range = qsmf::tune::Range{lh[0], lh[1]};
  }
  if (objective == "value") {
    o.objective = qsmf::tune::Objective::value;
  } else if (objective == "derivative") {
    o.objective = qsmf::tune::Objective::derivative;
  } else {
    error = "qsmf-tune: --objective: '" + objective + "' is not value or derivative";
    return false;
  }
  return true;
}

val tune(const val& u_in, double T, const val& sentinels, const val& range,
         const std::string& objective) {
  const std::vector<double> u = emscripten::convertJSArrayToNumberVector<double>(u_in);
  qsmf::tune::Options o;
  std::string error;
  if (!tune_options(sentinels, range, objective, o, error)) return result_error(error);
  val r = val::object();
  try {
    r.set("json", qsmf::tune::to_json(qsmf::tune::tune(std::span<const double>(u), T, o)));
    r.set("error", std::string());
  } catch (const qsmf::tune::Error& e) { r.set("error", std::string("qsmf-tune: ") + e.what()); }
  return r;
}

// qsmf-tune --time-column: the samples onto one period (the median interval, or T where it is
// not null), then tuned there (qsmf/tune/timestamps.hpp).
val tune_timed(const val& t_in, const val& u_in, const val& T, const val& sentinels,
               const val& range, const std::string& objective) {
  const std::vector<double> t = emscripten::convertJSArrayToNumberVector<double>(t_in);
  const std::vector<double> u = emscripten::convertJSArrayToNumberVector<double>(u_in);
  qsmf::tune::Options o;
  std::string error;
  if (!tune_options(sentinels, range, objective, o, error)) return result_error(error);
  std::optional<double> T_given;
  if (!T.isNull() && !T.isUndefined()) T_given = T.as<double>();
  val r = val::object();
  try {
    r.set("json", qsmf::tune::to_json(qsmf::tune::tune(std::span<const double>(t),
                                                       std::span<const double>(u), T_given, o)));
    r.set("error", std::string());
  } catch (const qsmf::tune::Error& e) { r.set("error", std::string("qsmf-tune: ") + e.what()); }
  return r;
}

// {"kinds": [{"name": "qsmf", "params": [{"name": "F", "what": ..., "default": ...}, ...]}, ...]}
std::string kinds() {
  std::string s = "{\"kinds\": [";
  for (size_t i = 0; i < qsmf::registry::all_kinds.size(); ++i) {
    const qsmf::registry::Kind k = qsmf::registry::all_kinds[i];
    s += std::string(i ? ", " : "") + "{\"name\": \"" + qsmf::registry::name(k) +
         "\", \"params\": [";
    const auto ps = qsmf::registry::params(k);
    for (size_t j = 0; j < ps.size(); ++j) {
      s += std::string(j ? ", " : "") + "{\"name\": \"" + ps[j].name + "\", \"option\": \"" +
           qsmf::registry::option_name(ps[j]) +
           "\", \"has_default\": " + (ps[j].has_default ? "true" : "false") +
           ", \"default\": " + qsmf::registry::shortest(ps[j].default_value) + "}";
    }
    s += "]}";
  }
  return s + "]}";
}

std::string version() { return qsmf::program::version_summary(); }

}  // namespace

EMSCRIPTEN_BINDINGS(qsmf_playground) {
  emscripten::function("readSamples", &read_samples);
  emscripten::function("dbcSignals", &dbc_signals);
  emscripten::function("readCandump", &read_candump);
  emscripten::function("filter", &filter);
  emscripten::function("tune", &tune);
  emscripten::function("tuneTimed", &tune_timed);
  emscripten::function("kinds", &kinds);
  emscripten::function("version", &version);
}
