#pragma once
// Summaries of ratios for the validation tables: the median and the worst of the finite values,
// and the three-decimal text the tables print ("n/a" for none).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace qsmf::tune::validate {

inline double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline double worst(const std::vector<double>& v) {
  double w = std::nan("");
  for (double x : v)
    if (std::isfinite(x)) w = std::isfinite(w) ? std::fmax(w, x) : x;
  return w;
}

inline std::string f3(double x) {
  if (!std::isfinite(x)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", x);
  return b;
}

}  // namespace qsmf::tune::validate
