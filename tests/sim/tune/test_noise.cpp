// The noise estimate (qsmf/tune/noise.hpp) on noise whose covariances are known: white, white
// differenced once (MA(1), rho1 = -1/2, as an encoder's differenced velocity), and AR(1), which
// the MA(1) model does not cover and the whiteness check must flag.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/noise.hpp"

namespace {

using namespace qsmf::tune;

std::vector<double> motion(size_t n) {  // smooth: a slow sine and a parabola
  std::vector<double> s(n);
  for (size_t k = 0; k < n; ++k)
    s[k] = 3 * std::sin(2 * M_PI * 0.3e-3 * double(k)) + 1e-7 * double(k) * double(k);
  return s;
}

NoiseEstimate estimate(const std::vector<double>& u) {
  const std::vector<uint8_t> keep(u.size(), 1);
  return estimate_noise(u, keep, 0, u.size());
}

TEST(Noise, WhiteGaussian) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    qsmf::sim::Rng rng(seed);
    std::vector<double> u = motion(20000), n(u.size());
    for (size_t k = 0; k < u.size(); ++k) u[k] += n[k] = 0.1 * rng.normal();
    double realised = 0;
    for (double x : n) realised += x * x / double(n.size());
    const NoiseEstimate e = estimate(u);
    EXPECT_NEAR(e.gamma0 / realised, 1.0, 0.03) << seed;
    EXPECT_NEAR(e.rho1(), 0.0, 0.04) << seed;
    for (int lag = 1; lag <= 3; ++lag) EXPECT_NEAR(e.rho[lag], 0.0, 0.05) << seed << " lag " << lag;
  }
}

TEST(Noise, DifferencedWhiteIsMA1WithRhoMinusOneHalf) {
  for (uint64_t seed : {4u, 5u, 6u}) {
    qsmf::sim::Rng rng(seed);
    std::vector<double> u = motion(20000);
    double prev = 0.1 * rng.normal();
    for (double& x : u) {
      const double w = 0.1 * rng.normal();
      x += w - prev;  // variance 2 sigma^2, lag-1 covariance -sigma^2
      prev = w;
    }
    const NoiseEstimate e = estimate(u);
    EXPECT_NEAR(e.gamma0, 0.02, 0.02 * 0.05) << seed;
    EXPECT_NEAR(e.rho1(), -0.5, 0.03) << seed;
    EXPECT_NEAR(e.rho[1], -0.5, 0.05) << seed;  // the whiteness check agrees at lag 1
    EXPECT_NEAR(e.rho[2], 0.0, 0.05) << seed;
    EXPECT_NEAR(e.rho[3], 0.0, 0.05) << seed;
  }
}

TEST(Noise, AR1IsFlaggedBeyondLag1) {
  qsmf::sim::Rng rng(7);
  std::vector<double> u = motion(20000);
  double a = 0;
  for (double& x : u) {
    a = 0.6 * a + 0.1 * rng.normal();  // rho_j = 0.6^j
    x += a;
  }
  const NoiseEstimate e = estimate(u);
  // The MA(1) fit takes up lag 1 (and clamps it at 1/2); lag 2 shows what it cannot explain.
  EXPECT_GT(e.rho[2], 0.2);
}

TEST(Noise, StepsInTheTruthAndMaskedSamplesDoNotInflateIt) {
  qsmf::sim::Rng rng(8);
  std::vector<double> u(20000);
  std::vector<uint8_t> keep(u.size(), 1);
  for (size_t k = 0; k < u.size(); ++k) {
    u[k] = double(k / 1000) + 0.05 * rng.normal();  // a unit step every 1000 samples
    if (k % 97 == 0) {
      u[k] += 50;  // an impulse, masked
      keep[k] = 0;
    }
  }
  const NoiseEstimate e = estimate_noise(u, keep, 0, u.size());
  EXPECT_NEAR(std::sqrt(e.gamma0), 0.05, 0.05 * 0.05);
  EXPECT_NEAR(e.rho1(), 0.0, 0.05);
}

TEST(Noise, NoNoiseAndTooFewSamplesGiveZero) {
  const std::vector<double> clean = motion(500);
  EXPECT_NEAR(estimate(clean).gamma0, 0.0, 1e-12);
  const NoiseEstimate few = estimate(std::vector<double>(10, 1.0));
  EXPECT_EQ(few.pairs, 0u);
  EXPECT_EQ(few.gamma0, 0.0);
}

}  // namespace
