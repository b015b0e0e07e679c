#include "dbc_run.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "auto_tuning.hpp"
#include "dbc_range_note.hpp"
#include "filter_runner.hpp"
#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/dbc_log.hpp"
#include "qsmf/sim/recording.hpp"
#include "step_clock.hpp"

namespace qsmf::cli {
namespace {

bool write_out(const std::string& text) {
  return std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
}

void print_lines(const std::string& text) {  // one "qsmf-filter: ..." line per line of text
  for (std::size_t b = 0; b < text.size();) {
    const std::size_t e = text.find('\n', b);
    std::fprintf(stderr, "qsmf-filter: %s\n", text.substr(b, e - b).c_str());
    b = e == std::string::npos ? text.size() : e + 1;
  }
}

}  // namespace

int run_dbc(const Options& given) {
  std::vector<hal::DbcLogSample> samples;
  hal::DbcLogCounts counts;
  std::string error;
  const bool read_whole = hal::load_dbc_samples(*given.candump, *given.dbc, *given.signal,
                                                given.counter.value_or(std::string()),
                                                given.dbc_range, samples, counts, error);
  // A DBC or signal problem leaves no samples; a bad log line leaves the samples before it.
  if (!read_whole && samples.empty()) throw UsageError(error);

  Options o = given;
  if (o.T_from_timestamps) {
    const double T = median_interval(samples);
    if (!(T > 0))
      throw UsageError("--T from-timestamps: " + *o.candump + " has fewer than two samples of " +
                       *o.signal + " at different times, so no period to take");
    Number& nominal = o.params["T"];
    nominal.given = true;
    nominal.value = T;
    nominal.text.clear();
    qsmf::sim::append_number(nominal.text, T);
  }
  std::string range_note;
  if (o.F_range_from_input) {
    std::vector<double> u;
    for (const hal::DbcLogSample& s : samples)
      u.push_back(s.refused ? std::numeric_limits<double>::quiet_NaN() : s.value);
    range_note = set_F_range_from(o, u);
  }
  const auto runner = make_runner(o);
  std::optional<ParamTrace> trace;
  if (o.trace_params) trace.emplace(*o.trace_params);

  std::string out;
  out.reserve(1 << 16);
  StepClock clock(1e6);  // whole microseconds since the first sample
  char stamp[48];
  for (const hal::DbcLogSample& s : samples) {
    std::snprintf(stamp, sizeof stamp, "%" PRIu64 ".%06" PRIu32 " ", s.seconds, s.micros);
    out += stamp;
    qsmf::sim::append_number(out, s.value);
    out.push_back(' ');
    const double us = double(s.micros_since(samples.front()));
    const double dt = o.T_from_timestamps ? clock.dt(us) : 0.0;
    // A refused value (NaN, infinite, outside [min|max]) reaches the filter as NaN, which it
    // refuses and counts; the line still shows the value as decoded.
    const double u = s.refused ? std::numeric_limits<double>::quiet_NaN() : s.value;
    if (runner->step_value(u, dt, ' ', out)) clock.taken(us);
    if (trace) trace->after(*runner, double(s.seconds) + double(s.micros) / 1e6);  // the log's t
    out.push_back('\n');
    if (out.size() >= (1 << 16) - 128) {
      if (!write_out(out)) break;
      out.clear();
    }
  }
  const bool wrote = write_out(out) && std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (!read_whole) throw UsageError(error);
  print_lines(*o.candump + ": " + hal::describe(counts));
  const std::string note = dbc_range_note(counts, *o.signal, o.dbc_range.kind);
  if (!note.empty()) print_lines(note);
  if (o.T_from_timestamps) {
    char t[40];
    std::snprintf(t, sizeof t, "%.9g", o.param("T").value);
    print_lines(std::string("--T from-timestamps: nominal T ") + t + " s (the median interval)");
  }
  if (!range_note.empty()) print_lines(range_note);
  print_lines(runner->summary());
  if (trace && !trace->close()) {
    std::fprintf(stderr, "qsmf-filter: --trace-params %s: error writing the file\n",
                 o.trace_params->c_str());
    return 1;
  }
  if (!wrote) {
    std::fprintf(stderr, "qsmf-filter: error writing standard output\n");
    return 1;
  }
  return 0;
}

}  // namespace qsmf::cli
