#include "qsmf/sim/trace.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "qsmf/sim/text.hpp"

namespace qsmf::sim {

Trace read_csv_trace(const std::string& path, double T, const std::string& column,
                     const std::string& truth_column) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open input CSV");
  std::string line;
  if (!std::getline(f, line))
    throw std::runtime_error(path + ": empty file (a header line is expected)");
  std::vector<std::string> head = split(line, ",");
  for (auto& h : head) h = trim(h);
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
      throw std::runtime_error(path + ":1: no column named '" + column + "' in the header");
  }
  if (!truth_column.empty()) {
    vcol = find(truth_column);
    if (vcol < 0)
      throw std::runtime_error(path + ":1: no truth column named '" + truth_column +
                               "' in the header");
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
    if (trim(line).empty()) continue;
    const auto cells = split(line, ",");
    auto cell = [&](long c, const char* what) {
      if (size_t(c) >= cells.size())
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": missing " + what +
                                 " column '" + head[size_t(c)] + "'");
      const std::string s = trim(cells[size_t(c)]);
      if (s == "nan" || s == "NaN" || s.empty()) return std::nan("");
      return parse_double(
          s, path + ":" + std::to_string(lineno) + ": column '" + head[size_t(c)] + "'");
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
