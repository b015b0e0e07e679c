#include "qsmf/sim/metrics.hpp"

#include <cmath>
#include <limits>

namespace qsmf::sim {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
size_t first_index(const MetricWindows& w, size_t n) {
  const size_t k = size_t(std::ceil(w.settle / w.T - 1e-9));
  return k < n ? k : n;
}
}  // namespace

std::vector<RestWindow> rest_windows(const std::vector<double>& truth, const MetricWindows& w) {
  // Constant runs of the truth: those of at least min_rest are rest windows; any run of two or
  // more samples marks where an approach begins (a step begins at the new level's first sample,
  // a move at the end of the level before it).
  std::vector<RestWindow> out;
  const size_t n = truth.size();
  const size_t min_len = size_t(std::ceil(w.min_rest / w.T));
  double prev_level = w.initial_state;
  size_t prev_end = 0;
  size_t k = 0;
  while (k < n) {
    size_t e = k + 1;
    while (e < n && truth[e] == truth[k]) ++e;
    if (e - k >= 2) {
      if (e - k >= min_len) out.push_back({k, e, truth[k], prev_level, prev_end});
      prev_level = truth[k];
      prev_end = e;
    }
    k = e;
  }
  return out;
}

double roughness(const std::vector<double>& y, size_t from) {
  double s = 0;
  size_t m = 0;
  for (size_t k = from < 2 ? 2 : from; k < y.size(); ++k) {
    const double d = y[k] - 2 * y[k - 1] + y[k - 2];
    s += d * d;
    ++m;
  }
  return m ? std::sqrt(s / double(m)) : nan;
}

double rmse(const std::vector<double>& a, const std::vector<double>& b, size_t from) {
  double s = 0;
  size_t m = 0;
  for (size_t k = from; k < a.size() && k < b.size(); ++k) {
    const double d = a[k] - b[k];
    s += d * d;
    ++m;
  }
  return m ? std::sqrt(s / double(m)) : nan;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b, size_t from) {
  double m = 0;
  bool any = false;
  for (size_t k = from; k < a.size() && k < b.size(); ++k) {
    m = std::fmax(m, std::fabs(a[k] - b[k]));
    any = true;
  }
  return any ? m : nan;
}

double best_lag(const std::vector<double>& y, const std::vector<double>& x, size_t from,
                long max_lag) {
  const long n = long(y.size());
  auto mse = [&](long lag) {
    double s = 0;
    long m = 0;
    for (long k = long(from); k < n; ++k) {
      const long j = k - lag;
      if (j < 0 || j >= n) continue;
      const double d = y[size_t(k)] - x[size_t(j)];
      s += d * d;
      ++m;
    }
    return m ? s / double(m) : std::numeric_limits<double>::infinity();
  };
  std::vector<double> e(size_t(2 * max_lag + 1));
  long best = -max_lag;
  for (long l = -max_lag; l <= max_lag; ++l) {
    e[size_t(l + max_lag)] = mse(l);
    if (e[size_t(l + max_lag)] < e[size_t(best + max_lag)]) best = l;
  }
  double frac = 0;
  if (best > -max_lag && best < max_lag) {
    const double em = e[size_t(best - 1 + max_lag)], e0 = e[size_t(best + max_lag)],
                 ep = e[size_t(best + 1 + max_lag)];
    const double den = em - 2 * e0 + ep;
    if (den > 0) frac = 0.5 * (em - ep) / den;
  }
  return double(best) + frac;
}

Metrics score(const std::vector<double>& y, const std::vector<double>& dy,
              const std::vector<double>& truth, const std::vector<double>& truth_d,
              const MetricWindows& w) {
  Metrics m;
  const size_t n = y.size();
  const size_t from = first_index(w, n);
  m.rmse = rmse(y, truth, from);
  m.max_err = max_abs_diff(y, truth, from);
  m.lag = best_lag(y, truth, from, long(std::llround(w.max_lag / w.T))) * w.T;
  m.deriv_rmse = truth_d.size() == n ? rmse(dy, truth_d, from) : nan;
  m.roughness = roughness(y, from);

  double scale = 0;
  for (double v : truth) scale = std::fmax(scale, std::fabs(v));
  const double eps = 1e-9 * (scale > 0 ? scale : 1.0);
  const auto rests = rest_windows(truth, w);
  double os = 0;
  size_t flips = 0, rest_samples = 0;
  double tv = 0;
  const RestWindow* biggest = nullptr;
  for (const RestWindow& r : rests) {
    const double jump = r.level - r.prev_level;
    if (jump != 0) {
      const double s = jump > 0 ? 1.0 : -1.0;
      for (size_t k = r.begin; k < r.end; ++k)
        os = std::fmax(os, (y[k] - r.level) * s / std::fabs(jump));
      if (!biggest || std::fabs(jump) > std::fabs(biggest->level - biggest->prev_level))
        biggest = &r;
    }
    const size_t half = r.begin + (r.end - r.begin) / 2;
    const size_t h = half > from ? half : from;
    int last_sign = 0;
    for (size_t k = h + 1; k < r.end; ++k) {
      const double d = y[k] - y[k - 1];
      tv += std::fabs(d);
      ++rest_samples;
      if (std::fabs(d) <= eps) continue;
      const int sg = d > 0 ? 1 : -1;
      if (last_sign != 0 && sg != last_sign) ++flips;
      last_sign = sg;
    }
  }
  m.overshoot = os;
  const double rest_time = double(rest_samples) * w.T;
  m.chatter = rest_time > 0 ? double(flips) / rest_time : nan;
  m.tv_rest = rest_time > 0 ? tv / rest_time : nan;
  m.settling = nan;
  if (biggest) {
    const double band = w.settle_band * std::fabs(biggest->level - biggest->prev_level);
    size_t last_out = biggest->approach_begin;
    bool settled = false;
    for (size_t k = biggest->approach_begin; k < biggest->end; ++k) {
      if (std::fabs(y[k] - biggest->level) > band) last_out = k;
    }
    // It settled if it was inside the band for the final quarter of the window at least.
    settled = last_out + 1 < biggest->end - (biggest->end - biggest->begin) / 4;
    if (settled) m.settling = double(last_out + 1 - biggest->approach_begin) * w.T;
  }
  return m;
}

}  // namespace qsmf::sim
