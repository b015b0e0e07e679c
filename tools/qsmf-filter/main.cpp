// qsmf-filter: reads one sample per line from standard input, writes "x1 x2" per sample (or,
// with --candump, a DBC signal from a log: dbc_run.hpp).
// See --help (options.cpp) for the whole interface.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "dbc_run.hpp"
#include "filter_runner.hpp"
#include "input_lines.hpp"
#include "options.hpp"
#include "program.hpp"
#include "qsmf/sim/recording.hpp"

namespace {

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

int run(const qsmf::cli::Options& given) {
  using qsmf::cli::InputLines;
  std::ios::sync_with_stdio(false);
  qsmf::cli::Options o = given;
  // With --T from-timestamps the whole input is read first (its median interval is T).
  std::vector<std::string> buffered;
  const bool buffer = o.time_column && o.T_from_timestamps;
  if (buffer) {
    std::string line;
    while (std::getline(std::cin, line)) buffered.push_back(line);
    if (std::cin.bad()) {
      std::fprintf(stderr, "qsmf-filter: error reading standard input\n");
      return 1;
    }
    qsmf::cli::Number& nominal = o.params["T"];
    nominal.given = true;
    nominal.value = median_interval(o, buffered);
    nominal.text.clear();
    qsmf::sim::append_number(nominal.text, nominal.value);
  }
  const auto runner = qsmf::cli::make_runner(o);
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
  bool have_last = false;
  double last_t = 0;  // the time of the last sample the filter took: dt is measured from it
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
    // The first sample steps with T (the filter starts there); then dt since the last one taken.
    const double dt = o.time_column && have_last ? t - last_t : 0.0;
    bool accepted = false;
    if (!runner->step(l.sample, sep, out, dt, &accepted)) {
      if (!write_out(out)) return 1;  // what came before the bad line is still valid output
      std::fflush(stdout);
      return fail(input.not_a_number(l.sample));
    }
    if (accepted) {
      have_last = true;
      last_t = t;
    }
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
  if (buffer) {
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
