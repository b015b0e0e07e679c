// qsmf-filter: reads one sample per line from standard input, writes "x1 x2" per sample.
// See --help (options.cpp) for the whole interface.
#include <cstdio>
#include <iostream>
#include <string>
#include <string_view>

#include "csv_line.hpp"
#include "filter_runner.hpp"
#include "options.hpp"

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
  const auto runner = qsmf::cli::make_runner(o);
  const char sep = o.csv ? ',' : ' ';

  // With --csv the column is a number (from 1) or, if it is not all digits, a header name
  // looked up in the first non-blank line.
  std::size_t column = 0;  // 0-based
  bool column_by_name = false;
  bool expect_header = false;
  if (o.csv && o.column) {
    column_by_name = !qsmf::cli::is_column_number(*o.column);
    if (!column_by_name) {
      column = qsmf::cli::column_number(*o.column);
      if (column == 0) throw UsageError("--column: columns are counted from 1");
      --column;
    }
  }
  expect_header = o.csv && (column_by_name || o.header);

  std::ios::sync_with_stdio(false);
  std::string line, out;
  out.reserve(1 << 16);
  unsigned long long line_no = 0;
  while (std::getline(std::cin, line)) {
    ++line_no;
    const std::string_view text = qsmf::cli::trim(line);
    if (text.empty()) continue;
    std::string_view token = text;
    if (o.csv) {
      try {
        if (expect_header) {
          expect_header = false;
          if (column_by_name) column = qsmf::cli::find_column(text, *o.column, line_no);
          out += "x1,x2\n";
          continue;
        }
        token = qsmf::cli::csv_field(text, column, line_no);
      } catch (const UsageError&) {
        write_out(out);  // the lines before the bad one are valid output
        std::fflush(stdout);
        throw;
      }
    }
    if (!runner->step(token, sep, out)) {
      if (!write_out(out)) return 1;  // what came before the bad line is still valid output
      std::fflush(stdout);
      std::string msg = "line " + std::to_string(line_no);
      if (o.csv) msg += ", column " + std::to_string(column + 1);
      const std::string shown =
          token.size() > 40 ? std::string(token.substr(0, 40)) + "..." : std::string(token);
      msg += ": '" + shown + "' is not a number";
      if (o.csv && line_no == 1 && !o.header && !column_by_name)
        msg += " (a header line? use --header, or --column NAME)";
      return fail(msg);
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
  if (expect_header)
    return fail("the input is empty: no header line with the column '" + *o.column + "'");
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
    return run(o);
  } catch (const UsageError& e) { return fail(e.what()); }
}
