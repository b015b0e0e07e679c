// Generators and noise models: deterministic, matching an independent PRNG reference, and
// statistically right.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>

#include "qsmf/sim/noise.hpp"
#include "qsmf/sim/rng.hpp"
#include "qsmf/sim/signal.hpp"
#include "qsmf/sim/text.hpp"

using namespace qsmf::sim;

TEST(Rng, MatchesPythonReferenceBitForBit) {
  std::ifstream f(QSMF_SIM_GOLDEN "/prng.csv");
  ASSERT_TRUE(f) << "tests/sim/golden/prng.csv (from reference/prng_reference.py)";
  std::string line;
  std::getline(f, line);
  int rows = 0;
  uint64_t seed = ~0ull;
  Rng r(0);
  while (std::getline(f, line)) {
    const auto c = split(line, ",");
    const uint64_t s = std::stoull(c[0]);
    if (s != seed) {
      seed = s;
      r = Rng(s);
    }
    Rng copy = r;
    const uint64_t w = r.next();
    char hex[32];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(w));
    EXPECT_EQ(c[2], hex) << "seed " << s << " index " << c[1];
    EXPECT_EQ(copy.uniform(), std::stod(c[3])) << "seed " << s << " index " << c[1];
    ++rows;
  }
  EXPECT_EQ(rows, 32);
}

TEST(Rng, UniformIsInHalfOpenUnitIntervalAndBelowIsUnbiased) {
  Rng r(3);
  std::vector<int> hist(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++hist[r.below(7)];
  }
  for (int h : hist) EXPECT_NEAR(h, 10000, 5 * std::sqrt(10000 * 6.0 / 7.0));  // 5 sigma
}

TEST(Rng, NormalHasUnitVarianceAndZeroMean) {
  Rng r(5);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
}

namespace {
NoiseCounts noisify(const std::string& spec, std::vector<double>& x, uint64_t seed = 1,
                    double T = 1e-3) {
  std::vector<uint8_t> miss(x.size(), 0);
  NoiseCounts c;
  Rng r(seed);
  apply_noise(NoiseModel::parse(spec, "test"), r, 80.0, T, x, miss, c);
  return c;
}
}  // namespace

TEST(Noise, SingleImpulseDensityIsBinomial) {
  const size_t n = 1000000;
  std::vector<double> x(n, 0.0);
  const NoiseCounts c = noisify("impulse p=0.01 len=1 amp=5 pol=+", x);
  const double mean = 0.01 * n, sd = std::sqrt(n * 0.01 * 0.99);
  EXPECT_NEAR(double(c.impulses), mean, 5 * sd);
  size_t hit = 0;
  for (double v : x) {
    if (v != 0) {
      EXPECT_EQ(v, 5.0);
      ++hit;
    }
  }
  EXPECT_EQ(hit, c.impulses);
}

TEST(Noise, BurstLengthsHaveTheRequestedMeanAndPolarityIsMixed) {
  const size_t n = 1000000;
  std::vector<double> x(n, 0.0);
  const NoiseCounts c = noisify("impulse p=0.002 len=geometric:4 amp=uniform:1:2 pol=+-", x, 9);
  ASSERT_GT(c.bursts, 1000u);
  // Samples hit / bursts = mean length (bursts are back to back at most rarely at this density).
  EXPECT_NEAR(double(c.impulses) / double(c.bursts), 4.0, 0.25);
  size_t pos = 0, neg = 0;
  for (double v : x) {
    if (v > 0) {
      EXPECT_LE(v, 2.0 + 1e-12);
      EXPECT_GE(v, 1.0);
      ++pos;
    }
    if (v < 0) ++neg;
  }
  EXPECT_NEAR(double(pos) / double(pos + neg), 0.5, 0.05);
}

TEST(Noise, GeometricQuantileIsRight) {
  const Dist d = Dist::parse("geometric:4", "t");
  // P(len <= L) = 1 - 0.75^L: 0.95 is reached at L = 11 (0.75^10 = 0.056, 0.75^11 = 0.042).
  EXPECT_EQ(d.quantile_len(0.95), 11u);
  EXPECT_EQ(Dist::parse("3", "t").quantile_len(0.95), 3u);
  EXPECT_EQ(Dist::parse("uniform:1:10", "t").quantile_len(0.95), 10u);
}

TEST(Noise, DropoutsWriteTheFixedValue) {
  std::vector<double> x(100000, 33.0), y = x;
  const NoiseCounts c = noisify("dropout p=0.01 len=3 value=max", x, 4);
  const NoiseCounts d = noisify("dropout p=0.01 len=3 value=0", y, 4);
  EXPECT_EQ(c.dropped, d.dropped);
  size_t at_max = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    if (x[k] != 33.0) {
      EXPECT_EQ(x[k], 80.0);
      EXPECT_EQ(y[k], 0.0);
      ++at_max;
    }
  }
  EXPECT_EQ(at_max, c.dropped);
  EXPECT_NEAR(double(c.dropped) / 100000.0, 0.03 / (1 + 0.01 * 2), 0.004);  // p*L / (1 + p*(L-1))
}

TEST(Noise, QuantizeClipNanAndPulseAreExact) {
  std::vector<double> x{0.04, 0.06, -0.26, 1.0};
  noisify("quantize step=0.1", x);
  EXPECT_DOUBLE_EQ(x[0], 0.0);
  EXPECT_DOUBLE_EQ(x[1], 0.1);
  EXPECT_DOUBLE_EQ(x[2], -0.3);
  std::vector<double> y{-5, 0, 5, 10};
  EXPECT_EQ(noisify("clip lo=0 hi=5", y).clipped, 2u);
  EXPECT_EQ(y, (std::vector<double>{0, 0, 5, 5}));
  std::vector<double> z(1000, 1.0);
  const NoiseCounts c = noisify("nan p=0.1", z);
  EXPECT_EQ(size_t(std::count_if(z.begin(), z.end(), [](double v) { return std::isnan(v); })),
            c.nans);
  std::vector<double> p(100, 0.0);
  noisify("pulse at=0.010 dur=0.005 amp=2", p);
  for (size_t k = 0; k < p.size(); ++k) EXPECT_EQ(p[k], (k >= 10 && k < 15) ? 2.0 : 0.0) << k;
}

TEST(Noise, SameSeedSameSamplesDifferentSeedDifferent) {
  std::vector<double> a(5000, 0.0), b(5000, 0.0), c(5000, 0.0);
  noisify("gaussian sigma=1", a, 11);
  noisify("gaussian sigma=1", b, 11);
  noisify("gaussian sigma=1", c, 12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Noise, ParseErrorsNameTheProblem) {
  auto msg = [](const std::string& s) {
    try {
      NoiseModel::parse(s, "f.ini:3: noise");
    } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_NE(msg("impulse p=2 amp=1").find("probability"), std::string::npos);
  EXPECT_NE(msg("impulse p=0.1").find("needs amp="), std::string::npos);
  EXPECT_NE(msg("sparkle p=0.1").find("unknown model 'sparkle'"), std::string::npos);
  EXPECT_NE(msg("dropout p=0.1 len=geometric:0.5").find("MEAN >= 1"), std::string::npos);
  EXPECT_NE(msg("gaussian sigma=x").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(msg("gaussian sigma=1").find("no error"), std::string::npos);
}

TEST(Signal, MinimumJerkIsSmoothAndHasTheKnownPeakAcceleration) {
  const Signal s = Signal::parse("set 80; hold 0.5; minjerk -80 2.5; hold 1");
  EXPECT_DOUBLE_EQ(s.duration(), 4.0);
  EXPECT_DOUBLE_EQ(s.at(0.2).x, 80.0);
  EXPECT_NEAR(s.at(0.5 + 1.25).x, 0.0, 1e-12);  // symmetric: the middle is halfway
  EXPECT_NEAR(s.at(3.0).x, -80.0, 1e-12);
  EXPECT_NEAR(s.at(0.5 + 1e-9).v, 0.0, 1e-6);
  EXPECT_NEAR(s.at(0.5 + 1.25).v, -160.0 / 2.5 * 1.875, 1e-9);  // peak speed 15/8 A/D
  // Peak |acceleration| = 10 sqrt(3) / 3 A / D^2 at tau = 1/2 -+ sqrt(3)/6.
  EXPECT_NEAR(s.max_abs_accel(1e-4), 10.0 * std::sqrt(3.0) / 3.0 * 160.0 / 6.25, 1e-3);
  // Analytic derivatives agree with finite differences.
  for (double t : {0.7, 1.3, 2.1, 2.9}) {
    const double h = 1e-6;
    EXPECT_NEAR(s.at(t).v, (s.at(t + h).x - s.at(t - h).x) / (2 * h), 1e-5);
    EXPECT_NEAR(s.at(t).a, (s.at(t + h).v - s.at(t - h).v) / (2 * h), 1e-4);
  }
}

TEST(Signal, StepRampSineAndChirp) {
  const Signal st = Signal::parse("hold 0.1; set 1; hold 0.6");
  EXPECT_EQ(st.at(0.0999).x, 0.0);
  EXPECT_EQ(st.at(0.1).x, 1.0);  // the new level at the step's instant
  const Signal r = Signal::parse("ramp 2 1; hold 1");
  EXPECT_DOUBLE_EQ(r.at(0.5).x, 1.0);
  EXPECT_DOUBLE_EQ(r.at(0.5).v, 2.0);
  EXPECT_DOUBLE_EQ(r.at(1.5).x, 2.0);
  const Signal s = Signal::parse("sine 2 0.5 4");
  EXPECT_NEAR(s.at(0.5).x, 2.0, 1e-12);  // quarter period
  EXPECT_NEAR(s.at(0.0).v, 2.0 * 2 * std::numbers::pi * 0.5, 1e-12);
  const Signal c = Signal::parse("chirp 1 1 3 2");
  for (double t : {0.3, 1.1, 1.7}) {
    const double h = 1e-6;
    EXPECT_NEAR(c.at(t).v, (c.at(t + h).x - c.at(t - h).x) / (2 * h), 1e-4);
    EXPECT_NEAR(c.at(t).a, (c.at(t + h).v - c.at(t - h).v) / (2 * h), 1e-2);
  }
}

TEST(Signal, ParseErrorsNameTheSegment) {
  auto msg = [](const std::string& s) {
    try {
      Signal::parse(s);
    } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_NE(msg("set 1; wobble 3").find("unknown kind 'wobble'"), std::string::npos);
  EXPECT_NE(msg("minjerk 1").find("'minjerk' takes 2 numbers"), std::string::npos);
  EXPECT_NE(msg("hold -1").find("duration"), std::string::npos);
  EXPECT_NE(msg("").find("empty"), std::string::npos);
}
