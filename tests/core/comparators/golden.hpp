#pragma once
// Reads the golden vectors make_golden.py writes (beside this file): '#' lines are comments, the
// first other line holds the case's parameters, every further line one sample.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qsmf::test {

struct Golden {
  std::vector<double> params;
  std::vector<std::vector<double>> rows;

  std::vector<double> column(std::size_t c) const {
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r.at(c));
    return v;
  }
};

inline Golden load_golden(const std::string& name) {
  const std::string path = std::string(QSMF_COMPARATORS_GOLDEN_DIR) + "/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open golden file " + path + " (run make_golden.py)");
  Golden g;
  std::string line;
  bool have_params = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> v;
    std::istringstream ss(line);
    std::string tok;
    while (ss >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0')
        throw std::runtime_error(path + ": not a number: '" + tok + "'");
      v.push_back(x);
    }
    if (!have_params) {
      g.params = v;
      have_params = true;
    } else {
      g.rows.push_back(v);
    }
  }
  if (g.rows.empty()) throw std::runtime_error(path + ": no samples");
  return g;
}

inline double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = x < 0 ? (-x > m ? -x : m) : (x > m ? x : m);
  return m;
}

}  // namespace qsmf::test
