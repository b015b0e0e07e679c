#pragma once
// Reads the golden vectors written by reference/qsmf_reference.py (format documented there).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace qsmf::test {

struct GoldenRow {
  double u, dt, x1, x2;
};

struct GoldenCase {
  std::string name;
  std::string description;
  double F = 0, alpha = 0, T = 0, x1_0 = 0, x2_0 = 0;
  bool variable_dt = false;
  std::vector<GoldenRow> rows;
};

inline std::vector<double> split_numbers(const std::string& line, const std::string& where) {
  std::vector<double> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (end == cell.c_str() || *end != '\0')
      throw std::runtime_error(where + ": not a number: '" + cell + "'");
    out.push_back(v);
  }
  return out;
}

// Throws with the file and line on any malformed content, so a broken file fails loudly.
inline GoldenCase read_golden(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name + ".csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open golden file " + path);
  GoldenCase c;
  c.name = name;
  std::string line;
  int lineno = 0;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) throw std::runtime_error(path + ": missing " + what);
    ++lineno;
  };
  next("description");
  c.description = line.substr(line.size() > 2 ? 2 : 0);
  next("params header");
  if (line != "params,F,alpha,T,x1_0,x2_0,variable_dt")
    throw std::runtime_error(path + ": bad params header");
  next("params");
  const auto p = split_numbers(line, path + ":" + std::to_string(lineno));
  if (p.size() != 6) throw std::runtime_error(path + ": params line needs 6 fields");
  c.F = p[0];
  c.alpha = p[1];
  c.T = p[2];
  c.x1_0 = p[3];
  c.x2_0 = p[4];
  c.variable_dt = p[5] != 0.0;
  next("rows header");
  if (line != "u,dt,x1,x2") throw std::runtime_error(path + ": bad rows header");
  while (std::getline(in, line)) {
    ++lineno;
    const auto r = split_numbers(line, path + ":" + std::to_string(lineno));
    if (r.size() != 4)
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": need 4 fields");
    c.rows.push_back({r[0], r[1], r[2], r[3]});
  }
  if (c.rows.empty()) throw std::runtime_error(path + ": no samples");
  return c;
}

// Every case the reference script writes; the golden test runs each one.
inline const std::vector<std::string>& golden_case_names() {
  static const std::vector<std::string> names = {
      "step_from_rest", "step_large_negative", "step_moving_start", "sine_tracking", "ramp_pulses",
      "steady_pulses",  "noisy_impulses",      "ultrasonic_like",   "alpha1_step",   "alpha1_noisy",
      "params_fast",    "params_slow",         "params_alpha_1_5",  "variable_dt"};
  return names;
}

inline std::string golden_dir() { return QSMF_GOLDEN_DIR; }

}  // namespace qsmf::test
