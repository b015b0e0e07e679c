// qsmf-filter: reads one sample per line from standard input, writes "x1 x2" per sample (or,
// with --candump, a DBC signal from a log: dbc_run.hpp).
// See --help (options.cpp) for the whole interface.
#include <cstdio>
#include <iostream>
#include <string>
#include <string_view>

#include "dbc_run.hpp"
#include "filter_runner.hpp"
#include "input_lines.hpp"
#include "options.hpp"
#include "program.hpp"
#include "qsmf/hal/host/text_escape.hpp"

namespace {

using qsmf::cli::UsageError;

int fail(const std::string& message) {
  std::fprintf(stderr, "qsmf-filter: %s\n", message.c_str());
  return 2;
}

bool write_out(const std::string& text) {
  return std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
}

int run(const qsmf::cli::Options& o) {
  using qsmf::cli::InputLines;
  const auto runner = qsmf::cli::make_runner(o);
  const char sep = o.csv ? ',' : ' ';
  InputLines input(o);

  std::ios::sync_with_stdio(false);
  std::string line, out;
  out.reserve(1 << 16);
  while (std::getline(std::cin, line)) {
    InputLines::Line l;
    try {
      l = input.read(line);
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
    if (!runner->step(l.sample, sep, out)) {
      if (!write_out(out)) return 1;  // what came before the bad line is still valid output
      std::fflush(stdout);
      return fail(input.not_a_number(l.sample));
    }
    out.push_back('\n');
    if (out.size() >= (1 << 16) - 128) {
      if (!write_out(out)) break;
      out.clear();
    }
  }
  if (std::cin.bad()) {
    std::fprintf(stderr, "qsmf-filter: error reading standard input\n");
    return 1;
  }
  if (input.header_missing())
    return fail("the input is empty: no header line" +
                (o.column ? " with the column '" + qsmf::hal::escape_text(*o.column) + "'"
                          : std::string()));
  const bool wrote = write_out(out) && std::fflush(stdout) == 0 && !std::ferror(stdout);
  const std::string summary = runner->summary();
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
