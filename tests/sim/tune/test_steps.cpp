// The tuner's steps (qsmf/tune/steps.hpp): on signals whose jumps are known by construction,
// every jump is found where it is and with its size, and none is found in fast smooth motion or
// in an encoder's counts, however small their noise; without_steps against a running sum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/mask.hpp"
#include "qsmf/tune/steps.hpp"

namespace {

using namespace qsmf::tune;

struct Found {
  std::vector<Step> steps;
  std::vector<uint8_t> kept;
};

// The mask and its level as the tuner makes them (default options), then the steps.
Found steps_in(const std::vector<double>& u, double lattice = 0) {
  const Options o;
  const Mask m = make_mask(u, o);
  std::vector<uint8_t> kept(u.size());
  for (size_t k = 0; k < u.size(); ++k) kept[k] = m.cls[k] == SampleClass::kept;
  return {find_steps(u, kept, m.level, m.scale, lattice, o.hampel_level_half_window), kept};
}

// Step s lies at `want` or off it by masked samples only (the mask flags the readings at a jump
// more often than not; between them the readings cannot tell where it was).
bool placed_among_masked(const Found& f, size_t s, size_t want) {
  const size_t a = std::min(f.steps[s].at, want), b = std::max(f.steps[s].at, want);
  for (size_t i = a; i < b; ++i)
    if (f.kept[i]) return false;
  return true;
}

TEST(FindSteps, FindsEveryJumpWhereItIsAndItsSize) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    qsmf::sim::Rng rng(seed);
    const double sigma = rng.uniform(0.005, 0.03);
    std::vector<size_t> at;
    std::vector<double> jump, u;
    double level = 0;
    for (int s = 0; s < 6; ++s) {
      const size_t hold = 300 + rng.below(500);
      for (size_t i = 0; i < hold; ++i) {
        const double spike = rng.bernoulli(0.01) ? (rng.bernoulli(0.5) ? 1 : -1) : 0;
        u.push_back(level + sigma * rng.normal() + spike);
      }
      // At least 0.3, ten to sixty noise deviations, either way.
      const double j = (rng.bernoulli(0.5) ? 1 : -1) * rng.uniform(0.3, 1.5);
      level += j;
      at.push_back(u.size());
      jump.push_back(j);
    }
    at.pop_back();  // the last jump has no samples after it
    jump.pop_back();
    const Found f = steps_in(u);
    ASSERT_EQ(f.steps.size(), at.size()) << "seed " << seed;
    for (size_t s = 0; s < at.size(); ++s) {
      EXPECT_TRUE(placed_among_masked(f, s, at[s])) << "seed " << seed << " step " << s;
      EXPECT_NEAR(f.steps[s].jump, jump[s], 4 * sigma) << "seed " << seed << " step " << s;
    }
  }
}

TEST(FindSteps, FindsNoneInFastSmoothMotion) {
  // A sine whose slope reaches 3 noise deviations per sample, and minimum-jerk moves of the same
  // size as the steps above made in 5 to 20 samples: fast, but no jump within one sample (a move
  // of 5 leaves 2 readings clear of both sides on its way; one of 4 leaves 1, and is a jump).
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    qsmf::sim::Rng rng(seed);
    const double sigma = 0.01;
    std::vector<double> u;
    for (size_t k = 0; k < 4000; ++k)
      u.push_back(std::sin(2 * M_PI * double(k) / 200) * 3 * sigma * 200 / (2 * M_PI) +
                  sigma * rng.normal());
    EXPECT_EQ(steps_in(u).steps.size(), 0u) << "sine, seed " << seed;
    for (int len : {5, 8, 12, 20}) {
      u.clear();
      double level = 0;
      for (int m = 0; m < 6; ++m) {
        for (int i = 0; i < 400; ++i) u.push_back(level + sigma * rng.normal());
        const double j = rng.uniform(0.3, 1.5);
        for (int i = 1; i < len; ++i) {
          const double s = double(i) / len;
          u.push_back(level + j * s * s * s * (10 - 15 * s + 6 * s * s) + sigma * rng.normal());
        }
        level += j;
      }
      EXPECT_EQ(steps_in(u).steps.size(), 0u) << "moves of " << len << ", seed " << seed;
    }
  }
}

TEST(FindSteps, FindsNoneInAnEncodersCountsButFindsItsRealJumps) {
  // An angle read as whole counts, slow (a count every 250 samples) then fast (0.8 counts per
  // sample), a count of dither on a fifth of the samples: each count changes in one sample and
  // stays, which is motion, not a step.
  qsmf::sim::Rng rng(5);
  std::vector<double> u;
  for (size_t k = 0; k < 6000; ++k) {
    const double angle = k < 3000 ? 0.004 * double(k) : 12 + 0.8 * double(k - 3000);
    const double dither = rng.bernoulli(0.2) ? (rng.bernoulli(0.5) ? 1 : -1) : 0;
    u.push_back(std::floor(angle) + dither);
  }
  EXPECT_EQ(steps_in(u, 1).steps.size(), 0u);
  // Twenty counts at once, at rest, is a jump.
  for (size_t k = 0; k < u.size(); ++k) u[k] = (k < 2000 ? 0 : 20) + (rng.bernoulli(0.2) ? 1 : 0);
  const Found f = steps_in(u, 1);
  ASSERT_EQ(f.steps.size(), 1u);
  EXPECT_TRUE(placed_among_masked(f, 0, 2000)) << f.steps[0].at;
  EXPECT_NEAR(f.steps[0].jump, 20, 1.0);
}

TEST(WithoutSteps, SubtractsEveryJumpFromItsSampleOn) {
  const std::vector<double> y{1, 2, 3, 4, 5, 6};
  const std::vector<Step> steps{{2, 10, 0, 0, 2, 2}, {2, 1, 0, 0, 2, 2}, {5, -3, 0, 0, 5, 5}};
  const std::vector<double> got = without_steps(y, steps);
  const std::vector<double> want{1, 2, 3 - 11, 4 - 11, 5 - 11, 6 - 8};
  EXPECT_EQ(got, want);
  EXPECT_EQ(without_steps(y, {}), y);
  // A sample that is not a reading among a step's samples takes its side's level first.
  const std::vector<Step> one{{3, 10, 2.5, 12.5, 1, 5}};
  const std::vector<uint8_t> kept{1, 1, 0, 0, 1, 0};
  const std::vector<double> leveled{1, 2, 2.5, 12.5 - 10, 5 - 10, 6 - 10};
  EXPECT_EQ(without_steps(y, one, kept), leveled);
}

}  // namespace
