// qsmf::tune::kalman_ratio on recordings made by the very model it assumes (a velocity that is a
// random walk driven by white acceleration of sigma_a, white measurement noise of sigma_n): the
// prediction-error estimate must find sigma_a / sigma_n, with impulses and missing samples
// masked, and not be pulled by them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/kalman_ratio.hpp"
#include "qsmf/tune/mask.hpp"

namespace {

using namespace qsmf::tune;

// The discrete white-noise-acceleration model of kalman_cv.hpp, sampled every T.
std::vector<double> cv_recording(double sigma_a, double sigma_n, double T, size_t n,
                                 uint64_t seed) {
  qsmf::sim::Rng rng(seed);
  std::vector<double> u(n);
  double p = 0, v = 0;
  for (size_t k = 0; k < n; ++k) {
    const double a = sigma_a * rng.normal();
    p += v * T + 0.5 * a * T * T;
    v += a * T;
    u[k] = p + sigma_n * rng.normal();
  }
  return u;
}

Mask keep_all(size_t n) {
  Mask m;
  m.cls.assign(n, SampleClass::kept);
  return m;
}

TEST(KalmanRatio, FindsTheModelsRatio) {
  for (const double ratio : {30.0, 1e3, 1e5}) {
    const double T = 1e-3;
    const std::vector<double> u = cv_recording(ratio * 0.01, 0.01, T, 60000, 5);
    const KalmanRatio r = kalman_ratio(u, T, keep_all(u.size()));
    std::printf("ratio %.3g: found %.3g\n", ratio, r.ratio);
    EXPECT_GT(r.ratio, ratio / 1.5) << ratio;
    EXPECT_LT(r.ratio, ratio * 1.5) << ratio;
  }
}

// Impulses and dropouts the mask flags do not move the estimate (the filter predicts through
// them); the same impulses left in the kept samples do.
TEST(KalmanRatio, MaskedSamplesAreNotScored) {
  const double T = 1e-3, ratio = 1e3;
  std::vector<double> u = cv_recording(ratio * 0.01, 0.01, T, 60000, 6);
  Mask m = keep_all(u.size());
  qsmf::sim::Rng rng(7);
  for (size_t k = 0; k < u.size(); ++k)
    if (rng.bernoulli(0.03)) {
      u[k] = rng.bernoulli(0.5) ? 0.0 : u[k] + 5.0;
      m.cls[k] = SampleClass::impulse;
    }
  const double masked = kalman_ratio(u, T, m).ratio;
  EXPECT_GT(masked, ratio / 1.5);
  EXPECT_LT(masked, ratio * 1.5);
  const double unmasked = kalman_ratio(u, T, keep_all(u.size())).ratio;
  EXPECT_TRUE(unmasked < ratio / 1.5 || unmasked > ratio * 1.5) << unmasked;
}

TEST(KalmanRatio, TooFewSamplesIsAnError) {
  const std::vector<double> u{1.0, 2.0};
  EXPECT_THROW(kalman_ratio(u, 1e-3, keep_all(2)), Error);
}

}  // namespace
