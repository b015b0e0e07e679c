#include "qsmf/sim/trace.hpp"

#include <cmath>
#include <fstream>
#include <istream>
#include <stdexcept>

#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/sim/recording.hpp"

namespace qsmf::sim {

namespace {

// "f.csv:12:5: column 'pos': control character \x00 in '2\x003'": the byte, its line and column,
// the CSV column that holds it (by its header name where there is one) and that field's text.
[[noreturn]] void refuse_control_byte(const std::string& path, int lineno, std::string_view body,
                                      std::size_t at, const std::vector<std::string>& head) {
  const std::size_t field = csv_field_index_at(body, at);
  const std::string column = field < head.size() ? "column '" + hal::escape_text(head[field]) + "'"
                                                 : "column " + std::to_string(field + 1);
  throw std::runtime_error(path + ":" + std::to_string(lineno) + ":" + std::to_string(at + 1) +
                           ": " + column + ": control character " +
                           hal::escape_byte(static_cast<unsigned char>(body[at])) + " in '" +
                           hal::escape_text(csv_field(body, field).value_or(body)) + "'");
}

}  // namespace

Trace read_csv_trace(const std::string& path, double T, const std::string& column,
                     const std::string& truth_column) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open input CSV");
  return read_csv_trace(f, path, T, column, truth_column);
}

Trace read_csv_trace(std::istream& f, const std::string& path, double T, const std::string& column,
                     const std::string& truth_column) {
  std::string line;
  if (!std::getline(f, line))
    throw std::runtime_error(path + ": empty file (a header line is expected)");
  std::vector<std::string> head;
  {
    const std::string_view body = line_body(line);
    for (std::string_view h : csv_fields(body)) head.emplace_back(h);
    if (const std::size_t at = hal::find_control_byte(body); at != std::string_view::npos)
      refuse_control_byte(path, 1, body, at, {});
  }
  auto find = [&](const std::string& name) -> long {
    for (size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return long(i);
    return -1;
  };
  long tcol = find("t");
  if (tcol < 0) tcol = find("time");
  long ucol = -1, vcol = -1;
  if (!column.empty()) {
    ucol = find(column);
    if (ucol < 0)
      throw std::runtime_error(path + ":1: no column named '" + hal::escape_text(column) +
                               "' in the header");
  }
  if (!truth_column.empty()) {
    vcol = find(truth_column);
    if (vcol < 0)
      throw std::runtime_error(path + ":1: no truth column named '" +
                               hal::escape_text(truth_column) + "' in the header");
  }
  if (ucol < 0) {
    for (size_t i = 0; i < head.size(); ++i)
      if (long(i) != tcol && long(i) != vcol) {
        ucol = long(i);
        break;
      }
    if (ucol < 0)
      throw std::runtime_error(path + ":1: no input column (the header names only time/truth)");
  }
  Trace tr;
  tr.T = T;
  int lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string_view body = line_body(line);
    if (const std::size_t at = hal::find_control_byte(body); at != std::string_view::npos)
      refuse_control_byte(path, lineno, body, at, head);
    if (trim_blanks(body).empty()) continue;
    auto cell = [&](long c, const char* what) {
      const auto field = csv_field(body, size_t(c));
      const std::string where = path + ":" + std::to_string(lineno) + ": ";
      const std::string name = hal::escape_text(head[size_t(c)]);
      if (!field) throw std::runtime_error(where + "missing " + what + " column '" + name + "'");
      if (*field == "nan" || *field == "NaN" || field->empty()) return std::nan("");
      const auto x = read_double(*field);
      if (!x)
        throw std::invalid_argument(where + "column '" + name + "': '" + hal::escape_text(*field) +
                                    "' is not a number");
      return *x;
    };
    tr.u.push_back(cell(ucol, "input"));
    if (vcol >= 0) tr.truth.push_back(cell(vcol, "truth"));
    tr.t.push_back(tcol >= 0 ? cell(tcol, "time") : double(tr.u.size() - 1) * T);
  }
  if (tr.u.size() < 2) throw std::runtime_error(path + ": fewer than two samples");
  if (vcol >= 0) {
    // The truth's derivatives by central differences (for the F rule and derivative scores).
    const size_t n = tr.u.size();
    tr.truth_d.assign(n, 0);
    tr.truth_dd.assign(n, 0);
    for (size_t k = 1; k + 1 < n; ++k) {
      tr.truth_d[k] = (tr.truth[k + 1] - tr.truth[k - 1]) / (2 * T);
      tr.truth_dd[k] = (tr.truth[k + 1] - 2 * tr.truth[k] + tr.truth[k - 1]) / (T * T);
    }
  }
  return tr;
}

}  // namespace qsmf::sim
