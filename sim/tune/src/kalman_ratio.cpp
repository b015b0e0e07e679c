#include "qsmf/tune/kalman_ratio.hpp"

#include <cmath>
#include <cstddef>

#include "qsmf/comparators/kalman_cv.hpp"

namespace qsmf::tune {
namespace {

// Mean squared one-step prediction error of the CV Kalman filter with this ratio, started at the
// first kept sample at rest.
double prediction_mse(std::span<const double> u, double T, const Mask& m, double ratio) {
  const qsmf::KalmanCV<double> k{qsmf::KalmanCVParams<double>::from_ratio(ratio, T)};
  const qsmf::AlphaBeta<double> g = k.gains();
  size_t i = 0;
  while (i < u.size() && m.cls[i] != SampleClass::kept) ++i;
  double x = u[i], v = 0, acc = 0;  // v: velocity per sample
  size_t n = 0;
  for (++i; i < u.size(); ++i) {
    const double p = x + v;
    if (m.cls[i] != SampleClass::kept) {
      x = p;
      continue;
    }
    const double r = u[i] - p;
    acc += r * r;
    ++n;
    x = p + g.alpha * r;
    v += g.beta * r;
  }
  return acc / double(n);
}

}  // namespace

KalmanRatio kalman_ratio(std::span<const double> u, double T, const Mask& m) {
  if (m.count(SampleClass::kept) < 3) throw Error("kalman_ratio: fewer than 3 samples kept");
  // Kalata's index Lambda = ratio T^2 from 1e-8 to 1000 in quarter decades.
  const double inv_T2 = 1.0 / (T * T);
  auto mse_at = [&](double log_lambda) {
    return prediction_mse(u, T, m, std::pow(10.0, log_lambda) * inv_T2);
  };
  double best = -8, best_mse = mse_at(best);
  for (double l = -7.75; l <= 3.0 + 1e-9; l += 0.25) {
    const double e = mse_at(l);
    if (e < best_mse) {
      best = l;
      best_mse = e;
    }
  }
  // Golden section between the grid neighbours.
  double a = best - 0.25 < -8 ? -8 : best - 0.25, b = best + 0.25 > 3 ? 3 : best + 0.25;
  const double r = 0.6180339887498949;
  double c = b - r * (b - a), d = a + r * (b - a), fc = mse_at(c), fd = mse_at(d);
  for (int it = 0; it < 20; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = mse_at(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = mse_at(d);
    }
  }
  const double l = 0.5 * (a + b);
  const double e = mse_at(l);
  if (e < best_mse) return {std::pow(10.0, l) * inv_T2, e};
  return {std::pow(10.0, best) * inv_T2, best_mse};
}

}  // namespace qsmf::tune
