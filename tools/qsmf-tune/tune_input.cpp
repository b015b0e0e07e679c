#include "tune_input.hpp"

#include <limits>

#include "csv_line.hpp"
#include "number_text.hpp"
#include "tune_options.hpp"

namespace qsmf::cli {

Recording read_recording(const TuneOptions& o, std::istream& in) {
  if (o.node_input())
    throw UsageError("--config: the candump source is not built into this qsmf-tune");
  return read_numbers(in, o);
}

Recording read_numbers(std::istream& in, const TuneOptions& o) {
  Recording r;
  r.T = *o.T;
  r.filter_input = o.csv ? "--csv" + (o.column ? " --column " + *o.column : std::string()) +
                               (o.header ? " --header" : "")
                         : std::string();
  size_t column = 0;
  bool by_name = false, expect_header = false;
  if (o.csv && o.column) {
    by_name = !is_column_number(*o.column);
    if (!by_name) {
      column = column_number(*o.column);
      if (column == 0) throw UsageError("--column: columns are counted from 1");
      --column;
    }
  }
  expect_header = o.csv && (by_name || o.header);
  std::string line;
  unsigned long long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty()) continue;
    std::string_view token = text;
    if (o.csv) {
      if (expect_header) {
        expect_header = false;
        if (by_name) column = find_column(text, *o.column, line_no);
        continue;
      }
      token = csv_field(text, column, line_no);
    }
    const auto x = parse_double(token);
    if (!x) {
      std::string msg = "line " + std::to_string(line_no);
      if (o.csv) msg += ", column " + std::to_string(column + 1);
      const std::string shown =
          token.size() > 40 ? std::string(token.substr(0, 40)) + "..." : std::string(token);
      msg += ": '" + shown + "' is not a number";
      if (o.csv && line_no == 1 && !o.header && !by_name)
        msg += " (a header line? use --header, or --column NAME)";
      throw UsageError(msg);
    }
    r.t.push_back(double(r.u.size()) * r.T);
    r.u.push_back(*x);
  }
  if (in.bad()) throw std::runtime_error("error reading standard input");
  if (expect_header)
    throw UsageError("the input is empty: no header line with the column '" + *o.column + "'");
  return r;
}

}  // namespace qsmf::cli
