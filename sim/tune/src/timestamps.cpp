#include "qsmf/tune/timestamps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace qsmf::tune {
namespace {

std::string num(double x, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

double quantile(std::vector<double> v, double q) {
  const size_t i = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(i), v.end());
  return v[i];
}

}  // namespace

OnPeriod on_period(std::span<const double> t, std::span<const double> u, std::optional<double> T,
                   std::span<const double> sentinels) {
  if (t.size() != u.size())
    throw Error("the times and the samples differ in number (" + std::to_string(t.size()) +
                " and " + std::to_string(u.size()) + ")");
  std::vector<double> d;
  for (size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]))
      throw Error("time " + std::to_string(k) + " (from 0) is not a finite number");
    if (k > 0 && !(t[k] > t[k - 1]))
      throw Error("time " + std::to_string(k) + " (from 0), " + num(t[k], 17) +
                  ", is not after the one before, " + num(t[k - 1], 17) +
                  ": the times must increase");
    if (k > 0) d.push_back(t[k] - t[k - 1]);
  }
  OnPeriod r;
  Timing& tm = r.timing;
  tm.intervals = d.size();
  if (!d.empty()) {
    tm.median = quantile(d, 0.5);
    tm.p05 = quantile(d, 0.05);
    tm.p95 = quantile(d, 0.95);
    tm.max = *std::max_element(d.begin(), d.end());
  }
  if (T) {
    tm.T = *T;
  } else {
    if (d.empty()) throw Error("fewer than two time stamps: no interval to take as T");
    // To 9 significant digits: a median of intervals in ms carries their rounding to s.
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", tm.median);
    tm.T = std::strtod(b, nullptr);
    tm.T_is_median = true;
  }
  if (!(std::isfinite(tm.T) && tm.T > 0))
    throw Error("T must be finite and > 0, got " + num(tm.T, 17));
  tm.jitter = (tm.p95 - tm.p05) / (2 * tm.T);
  // The grid t0 + j T over the recording. Between two readings less than 1.5 T apart, the
  // straight line through them; where either is not a reading (NaN, Inf, a sentinel), the nearer
  // sample as it is (so that a sentinel stays one); in a gap, NaN (held).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto reading = [&](double x) {
    if (!std::isfinite(x)) return false;
    for (double s : sentinels)
      if (x == s) return false;
    return true;
  };
  if (t.empty()) return r;
  const size_t m = size_t(std::floor((t.back() - t.front()) / tm.T + 1e-9)) + 1;
  r.u.reserve(m);
  size_t k = 0;  // t[k] <= tau < t[k + 1]
  size_t last_gap = size_t(-1);
  for (size_t j = 0; j < m; ++j) {
    const double tau = t.front() + double(j) * tm.T;
    while (k + 1 < t.size() && t[k + 1] <= tau) ++k;
    if (k + 1 >= t.size()) {
      r.u.push_back(u[k]);
      continue;
    }
    const double span = t[k + 1] - t[k], f = (tau - t[k]) / span;
    if (span >= 1.5 * tm.T) {
      const bool near = f * span <= 0.5 * tm.T || (1 - f) * span <= 0.5 * tm.T;
      if (!near) {
        ++tm.held;
        if (last_gap != k) ++tm.gaps;
        last_gap = k;
      }
      r.u.push_back(!near ? nan : f < 0.5 ? u[k] : u[k + 1]);
    } else if (f < 1e-9 || !reading(u[k]) || !reading(u[k + 1])) {
      r.u.push_back(f < 0.5 ? u[k] : u[k + 1]);
    } else {
      r.u.push_back(u[k] + f * (u[k + 1] - u[k]));
    }
  }
  return r;
}

Result tune(std::span<const double> t, std::span<const double> u, std::optional<double> T,
            const Options& options) {
  const OnPeriod p = on_period(t, u, T, options.sentinels);
  // The filter steps over the measured dt, and the gated search scores at one period: not offered.
  Options o = options;
  o.gated_stage = false;
  Result r = tune(p.u, p.timing.T, o);
  r.timing = p.timing;
  const Timing& tm = p.timing;
  if (tm.jitter > 0.05)
    r.warnings.push_back(
        "the intervals jitter by +-" + num(100 * tm.jitter, 2) + " % about T = " + num(tm.T, 4) +
        " s (5-95 %: " + num(tm.p05, 3) + "-" + num(tm.p95, 3) +
        " s): the tuner scores at one period (its references assume equal spacing), so the "
        "readings were interpolated onto it; the filter steps over the measured dt "
        "(qsmf-filter --time-column)");
  if (tm.held > 0)
    r.warnings.push_back(std::to_string(tm.gaps) + " gaps of 1.5 T or more (the longest " +
                         num(tm.max, 3) + " s): " + std::to_string(tm.held) +
                         " periods in them were held (NaN) for the tuning");
  return r;
}

}  // namespace qsmf::tune
