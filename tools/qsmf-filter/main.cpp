// qsmf-filter: reads one sample per line from standard input, writes "x1 x2" per sample (or,
// with --candump, a DBC signal from a log: dbc_run.hpp).
// See --help (options.cpp) for the whole interface.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "auto_tuning.hpp"
#include "dbc_run.hpp"
#include "filter_runner.hpp"
#include "input_lines.hpp"
#include "options.hpp"
#include "program.hpp"
#include "qsmf/sim/recording.hpp"
#include "step_clock.hpp"

namespace {

using qsmf::cli::StepClock;
using qsmf::cli::UsageError;

int fail(const std::string& message) {
  std::fprintf(stderr, "qsmf-filter: %s\n", message.c_str());
  return 2;
}

bool write_out(const std::string& text) {
  return std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
}

// --T from-timestamps with --time-column: the input read whole, and T the median interval
// between its time stamps (a bad line stops before any output).
double median_interval(const qsmf::cli::Options& o, const std::vector<std::string>& text) {
  using qsmf::cli::InputLines;
  InputLines input(o);
  std::vector<double> t;
  for (const std::string& line : text) {
    const InputLines::Line l = input.read(line);
    if (l.kind == InputLines::Kind::sample) t.push_back(input.time_of(l));
  }
  std::vector<double> d;
  for (size_t k = 1; k < t.size(); ++k) d.push_back(t[k] - t[k - 1]);
  if (d.empty())
    throw UsageError(
        "--time-column: fewer than two samples, so no interval to take as T "
        "(give --T)");
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
  // To 9 significant digits, as qsmf-tune takes it: the median of intervals in milliseconds
  // carries their rounding to seconds in its last bits.
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", d[d.size() / 2]);
  return std::strtod(b, nullptr);
}

// The numbers of the sample lines (a line that is not a number is left for the run to report at
// its line), for the range --F auto takes from the input.
std::vector<double> samples_of(const qsmf::cli::Options& o, const std::vector<std::string>& text) {
  using qsmf::cli::InputLines;
  InputLines input(o);
  std::vector<double> u;
  for (const std::string& line : text) {
    try {
      const InputLines::Line l = input.read(line);
      if (l.kind != InputLines::Kind::sample) continue;
      if (const auto x = qsmf::sim::read_double(l.sample)) u.push_back(*x);
    } catch (const UsageError&) {
      break;  // the run stops at this line and says why
    }
  }
  return u;
}

int run(const qsmf::cli::Options& given) {
  using qsmf::cli::InputLines;
  std::ios::sync_with_stdio(false);
  qsmf::cli::Options o = given;
  // With --T from-timestamps the whole input is read first (its median interval is T).
  std::vector<std::string> buffered;
  const bool buffer = (o.time_column && o.T_from_timestamps) || o.F_range_from_input;
  std::string range_note;
  if (buffer) {
    std::string line;
    while (std::getline(std::cin, line)) buffered.push_back(line);
    if (std::cin.bad()) {
      std::fprintf(stderr, "qsmf-filter: error reading standard input\n");
      return 1;
    }
  }
  if (o.time_column && o.T_from_timestamps) {
    qsmf::cli::Number& nominal = o.params["T"];
    nominal.given = true;
    nominal.value = median_interval(o, buffered);
    nominal.text.clear();
    qsmf::sim::append_number(nominal.text, nominal.value);
  }
  if (o.F_range_from_input) range_note = qsmf::cli::set_F_range_from(o, samples_of(o, buffered));
  const auto runner = qsmf::cli::make_runner(o);
  std::optional<qsmf::cli::ParamTrace> trace;
  if (o.trace_params) trace.emplace(*o.trace_params);
  size_t index = 0;  // of the sample: its time is index T without time stamps
  const char sep = o.csv ? ',' : ' ';
  InputLines input(o);

  std::string line, out;
  out.reserve(1 << 16);
  size_t next = 0;
  auto next_line = [&](std::string& l) -> bool {
    if (!buffer) return bool(std::getline(std::cin, l));
    if (next >= buffered.size()) return false;
    l = std::move(buffered[next++]);
    return true;
  };
  StepClock clock;  // seconds
  while (next_line(line)) {
    InputLines::Line l;
    double t = 0;
    try {
      l = input.read(line);
      if (l.kind == InputLines::Kind::sample && o.time_column) t = input.time_of(l);
    } catch (const UsageError&) {
      write_out(out);  // the lines before the bad one are valid output
      std::fflush(stdout);
      throw;
    }
    if (l.kind == InputLines::Kind::blank) continue;
    if (l.kind == InputLines::Kind::header) {
      out += "x1,x2\n";
      continue;
    }
    const double dt = o.time_column ? clock.dt(t) : 0.0;
    bool accepted = false;
    if (!runner->step(l.sample, sep, out, dt, &accepted)) {
      if (!write_out(out)) return 1;  // what came before the bad line is still valid output
      std::fflush(stdout);
      return fail(input.not_a_number(l.sample));
    }
    if (accepted) clock.taken(t);
    if (trace) trace->after(*runner, o.time_column ? t : double(index) * o.param("T").value);
    ++index;
    out.push_back('\n');
    if (out.size() >= (1 << 16) - 128) {
      if (!write_out(out)) break;
      out.clear();
    }
  }
  if (!buffer && std::cin.bad()) {
    std::fprintf(stderr, "qsmf-filter: error reading standard input\n");
    return 1;
  }
  if (input.header_missing()) return fail(input.header_missing_message());
  const bool wrote = write_out(out) && std::fflush(stdout) == 0 && !std::ferror(stdout);
  std::string summary = runner->summary();
  if (!range_note.empty()) summary = range_note + "\n" + summary;
  if (trace && !trace->close()) {
    std::fprintf(stderr, "qsmf-filter: --trace-params %s: error writing the file\n",
                 o.trace_params->c_str());
    return 1;
  }
  if (o.time_column && o.T_from_timestamps) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", o.param("T").value);
    summary += std::string("--time-column: nominal T ") + b + " s (the median interval)\n";
  }
  for (std::size_t b = 0; b < summary.size();) {  // one "qsmf-filter: ..." line per counter
    const std::size_t e = summary.find('\n', b);
    std::fprintf(stderr, "qsmf-filter: %s\n", summary.substr(b, e - b).c_str());
    b = e == std::string::npos ? summary.size() : e + 1;
  }
  if (!wrote) {
    std::fprintf(stderr, "qsmf-filter: error writing standard output\n");
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const qsmf::cli::Options o = qsmf::cli::parse_options(argc, argv);
    if (o.help) {
      std::fputs(qsmf::cli::help_text, stdout);
      return std::fflush(stdout) == 0 ? 0 : 1;
    }
    if (o.version) return qsmf::program::print_version("qsmf-filter");
    return o.candump ? qsmf::cli::run_dbc(o) : run(o);
  } catch (const UsageError& e) { return fail(e.what()); }
}
