// The tuner's masking (qsmf/tune/mask.hpp): the running median against a sort of every window,
// the robust scale, and the Hampel identifier on signals whose impulses are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/mask.hpp"

namespace {

using namespace qsmf::tune;

TEST(RunningMedian, EqualsTheMedianOfEveryShrunkWindow) {
  qsmf::sim::Rng rng(11);
  for (size_t n : {1u, 2u, 3u, 7u, 40u, 301u})
    for (size_t K : {0u, 1u, 2u, 5u, 17u}) {
      std::vector<double> x(n);
      // Many ties; one draw per statement (the order of an expression's operands is unspecified).
      for (double& v : x) {
        const double whole = double(rng.below(7)) - 3.0;
        v = whole + (rng.bernoulli(0.3) ? rng.uniform() : 0.0);
      }
      const std::vector<double> got = running_median(x, K);
      ASSERT_EQ(got.size(), n);
      for (size_t k = 0; k < n; ++k) {
        const size_t h = std::min({K, k, n - 1 - k});
        std::vector<double> w(x.begin() + std::ptrdiff_t(k - h),
                              x.begin() + std::ptrdiff_t(k + h + 1));
        std::sort(w.begin(), w.end());
        EXPECT_EQ(got[k], w[w.size() / 2]) << "n " << n << " K " << K << " k " << k;
      }
    }
}

TEST(RobustScale, IsTheStandardDeviationForGaussianAndNotZeroForQuantisedData) {
  qsmf::sim::Rng rng(3);
  std::vector<double> g(200000);
  for (double& v : g) v = 2.5 * rng.normal();
  EXPECT_NEAR(robust_scale(g), 2.5, 0.02);
  // 60 % zeros: the median of |r| is 0, the 75th percentile is not.
  std::vector<double> q(1000, 0.0);
  for (size_t i = 0; i < 400; ++i) q[i] = (i % 2 ? 1.0 : -1.0);
  EXPECT_NEAR(robust_scale(q), 1.0 / 1.1503493803760079, 1e-12);
  std::vector<double> none;
  EXPECT_EQ(robust_scale(none), 0.0);
}

TEST(LongestCluster, JoinsRunsAcrossShortGaps) {
  const std::vector<uint8_t> f{0, 1, 1, 0, 0, 1, 0, 0, 0, 0, 1, 1, 1, 0};
  EXPECT_EQ(longest_cluster(f, 0), 3u);
  EXPECT_EQ(longest_cluster(f, 2), 5u);  // samples 1..5
  EXPECT_EQ(longest_cluster(f, 4), 12u);
  EXPECT_EQ(longest_cluster(std::vector<uint8_t>(5, 0), 3), 0u);
}

// A 0.5 Hz sine at 1 kHz with Gaussian noise and impulse bursts up to 25 samples long whose
// positions are known.
struct Burst {
  std::vector<double> u, truth;
  std::vector<uint8_t> impulse;
};
Burst bursty(uint64_t seed, double p, size_t max_len) {
  qsmf::sim::Rng rng(seed);
  Burst b;
  const size_t n = 8000;
  for (size_t k = 0; k < n; ++k) {
    b.truth.push_back(20 + 10 * std::sin(2 * M_PI * 0.5 * 1e-3 * double(k)));
    b.u.push_back(b.truth.back() + 0.05 * rng.normal());
    b.impulse.push_back(0);
  }
  for (size_t k = 100; k < n - 100;) {
    if (!rng.bernoulli(p)) {
      ++k;
      continue;
    }
    const size_t len = 1 + rng.below(max_len);
    const double sign = rng.bernoulli(0.5) ? 1 : -1;
    const double amp = sign * rng.uniform(5, 20);
    for (size_t j = 0; j < len && k < n - 100; ++j, ++k) {
      b.u[k] += amp;
      b.impulse[k] = 1;
    }
  }
  return b;
}

TEST(Mask, FlagsEveryImpulseOfDenseLongBurstsAndFewCleanSamples) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const Burst b = bursty(seed, 0.01, 25);
    const Mask m = make_mask(b.u, Options{});
    size_t missed = 0, false_pos = 0, impulses = 0;
    double level_sq = 0;
    for (size_t k = 0; k < b.u.size(); ++k) {
      impulses += b.impulse[k];
      missed += b.impulse[k] && m.cls[k] == SampleClass::kept;
      false_pos += !b.impulse[k] && m.cls[k] != SampleClass::kept;
      level_sq += (m.level[k] - b.truth[k]) * (m.level[k] - b.truth[k]);
    }
    EXPECT_GT(impulses, 500u);
    EXPECT_EQ(missed, 0u) << "seed " << seed;
    EXPECT_LT(false_pos, b.u.size() / 200) << "seed " << seed;
    // The level is the truth's estimate under the impulses too: well within the noise.
    EXPECT_LT(std::sqrt(level_sq / double(b.u.size())), 0.05) << "seed " << seed;
    EXPECT_NEAR(m.scale, 0.05, 0.01);
    EXPECT_GE(m.half_window, 15u);  // grown for the 25-sample bursts where needed
  }
}

TEST(Mask, ClassifiesSentinelsRangeAndNonFiniteBeforeTheHampelIdentifier) {
  std::vector<double> u;
  for (int k = 0; k < 400; ++k) u.push_back(30 + 0.01 * k + 0.1 * std::sin(k));
  u[10] = 0;                                        // sentinel
  u[11] = 80;                                       // sentinel
  u[20] = std::nan("");                             // non-finite
  u[21] = std::numeric_limits<double>::infinity();  // non-finite
  u[30] = 95;                                       // out of range
  u[200] = 45;                                      // in range, an impulse
  Options o;
  o.sentinels = {0, 80};
  o.range = Range{10, 90};
  const Mask m = make_mask(u, o);
  EXPECT_EQ(m.cls[10], SampleClass::sentinel);
  EXPECT_EQ(m.cls[11], SampleClass::sentinel);
  EXPECT_EQ(m.cls[20], SampleClass::nonfinite);
  EXPECT_EQ(m.cls[21], SampleClass::nonfinite);
  EXPECT_EQ(m.cls[30], SampleClass::out_of_range);
  EXPECT_EQ(m.cls[200], SampleClass::impulse);
  EXPECT_EQ(m.count(SampleClass::kept), 400u - 6u);
  for (size_t k = 0; k < u.size(); ++k) EXPECT_TRUE(std::isfinite(m.level[k])) << k;
  EXPECT_NEAR(m.level[200], 32.0, 0.2);  // interpolated under the impulse
}

TEST(Mask, RefusesARecordingWithNothingToKeep) {
  Options o;
  o.sentinels = {0};
  EXPECT_THROW(make_mask(std::vector<double>(50, 0.0), o), Error);
  EXPECT_THROW(make_mask(std::vector<double>(50, std::nan("")), Options{}), Error);
}

}  // namespace
