// The paper's properties of algorithm (21), checked on qsmf::Filter<float> and Filter<double>
// without any reference implementation: exact reaching, no chattering, settling time, no
// overshoot, state carry-over, symmetry, and step(u, T) == step(u) bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "qsmf/qsmf.hpp"

namespace {

template <class R> bool same_bits(R a, R b) { return std::memcmp(&a, &b, sizeof(R)) == 0; }

template <class R> class Properties : public ::testing::Test {};
using FloatTypes = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Properties, FloatTypes);

// Within n ulps of target (x1 of float cannot always be u exactly: the last step lands on a
// neighbour when u's ulp is below the rounding of x1 + v).
template <class R> bool within_ulps(R x, R target, int n) {
  const R ulp =
      std::nextafter(std::fabs(target), std::numeric_limits<R>::infinity()) - std::fabs(target);
  return std::fabs(x - target) <= R(n) * ulp;
}

template <class R> R ulp_of(R x) {
  return std::nextafter(std::fabs(x), std::numeric_limits<R>::infinity()) - std::fabs(x);
}

// A documented limit of the float filter: where one ulp of u exceeds c = F T^2 (|u| > c / eps,
// 1678 units for F = 200, T = 1 ms), the last braking step can be smaller than half an ulp of x1,
// so x1 stops one ulp from u and x2 keeps the tiny value of that step (|x2| < ulp(u) / T)
// instead of 0. It still never overshoots and never chatters (x2 keeps its sign).
template <class R> void check_float_coarse_step(R u) {
  qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
  const double predicted = 2.0 * std::sqrt(std::fabs(double(u)) / 200.0) / 0.001;
  int prev_sign = 0;
  for (int k = 1; k < int(predicted) + 3000; ++k) {
    f.step(u);
    ASSERT_LE(std::fabs(f.value()), std::fabs(u)) << "overshoot at " << k;
    const int sign = f.derivative() > R(0) ? 1 : (f.derivative() < R(0) ? -1 : 0);
    ASSERT_FALSE(sign != 0 && prev_sign != 0 && sign != prev_sign) << "x2 changed sign at " << k;
    if (sign != 0) prev_sign = sign;
  }
  EXPECT_TRUE(within_ulps(f.value(), u, 1)) << f.value();
  EXPECT_LT(std::fabs(f.derivative()), ulp_of(u) / R(0.001));
}

// Fig. 10: from rest, a step of height A settles in the continuous-time 2 sqrt(A/F) (bang-bang:
// accelerate at F to A/2, brake at F), reaches (u, 0) exactly in double (within 2 ulps in float),
// and stays there: x2 never changes sign (no chattering) and x1 never passes u (no overshoot).
// Steps far below c = F T^2 (2e-4 here) are the one place where rounding shows: v* = c - sqrt(.)
// has an absolute error of ~1.5 eps c, so x1 may pass u by at most 2 eps c before it lands; the
// test checks that bound for them instead of strict monotonicity.
TYPED_TEST(Properties, StepFromRestReachesTargetAndStays) {
  using R = TypeParam;
  const bool is_double = sizeof(R) == 8;
  const double c = 200.0 * 0.001 * 0.001;
  const R eps = std::numeric_limits<R>::epsilon();
  for (const double A : {1.0, 0.37, 123.456, -5.0, 1e-3, -2500.0, 3e4, 3e-5, -7e-7, 1e-9}) {
    SCOPED_TRACE(A);
    const bool below_c = std::fabs(A) < c;
    if (!is_double && ulp_of(R(A)) > R(c)) {
      check_float_coarse_step(R(A));
      continue;
    }
    qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
    const R u = R(A);
    const R overshoot_tol = below_c ? R(2) * eps * R(c) : R(0);
    const double predicted = 2.0 * std::sqrt(std::fabs(A) / 200.0) / 0.001;  // in samples
    const int n = int(predicted) + 3000;
    int settled = -1;  // first sample at (u, 0) (exactly in double, 2 ulps in float)
    int near = -1;     // first sample within c of u (the last ~1.4 samples of the approach)
    int last_sign_change = -1;
    int prev_sign = 0;
    for (int k = 1; k <= n; ++k) {
      f.step(u);
      const R x1 = f.value();
      const R x2 = f.derivative();
      ASSERT_LE(std::fabs(x1), std::fabs(u) + overshoot_tol) << "overshoot at " << k;
      ASSERT_GE(x1 * u, R(0)) << "moved away from the target at " << k;
      const int sign = x2 > R(0) ? 1 : (x2 < R(0) ? -1 : 0);
      if (sign != 0 && prev_sign != 0 && sign != prev_sign) last_sign_change = k;
      if (sign != 0) prev_sign = sign;
      const bool at_target = is_double ? (x1 == u) : within_ulps(x1, u, 2);
      if (settled < 0 && at_target && x2 == R(0)) settled = k;
      if (near < 0 && std::fabs(double(x1) - double(u)) <= c) near = k;
      if (settled > 0) {
        ASSERT_TRUE(is_double ? x1 == u : within_ulps(x1, u, 2)) << "left the target at " << k;
        ASSERT_EQ(x2, R(0)) << "chattering at " << k;
      }
    }
    if (!below_c) { EXPECT_EQ(last_sign_change, -1) << "x2 changed sign: overshoot or chattering"; }
    ASSERT_GT(settled, 0) << "never reached (u, 0)";
    // The continuous-time settling time, to within the discretisation: within c of u at most 5
    // samples later, and exactly there after the few more steps of the final (quadratically
    // converging) approach to the surface.
    std::printf("[settle] %s A=%-8g predicted %.1f samples, within c: %d, exact: %d\n",
                is_double ? "double" : "float ", A, predicted, near, settled);
    EXPECT_GE(near, int(predicted) - 2);
    EXPECT_LE(near, int(predicted) + 5) << "predicted " << predicted << " samples";
    EXPECT_LE(settled, int(predicted) + 12) << "predicted " << predicted << " samples";
    EXPECT_EQ(f.rejected(), 0u);
    EXPECT_EQ(f.saturated(), 0u);
  }
}

// The last steps of settling land on the target exactly for targets of every magnitude, also
// far below c and far above it, approached from either side and from a moving start (float up
// to 10^3.2, below the coarse limit described at check_float_coarse_step).
TYPED_TEST(Properties, SettlesExactlyAtAnyMagnitude) {
  using R = TypeParam;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> mant(-1.0, 1.0), expo(-12.0, sizeof(R) == 8 ? 6.0 : 3.2);
  for (int trial = 0; trial < 2000; ++trial) {
    const R u = R(mant(rng) * std::pow(10.0, expo(rng)));
    const R from = R(double(u) * (1.0 + 0.5 * mant(rng)) + 1e-6 * mant(rng));
    qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
    f.reset(from, R(mant(rng) * 1e-3));
    const double dist = std::fabs(double(u) - double(from)) + 1e-6;
    const int n = int(3.0 * std::sqrt(dist / 200.0) / 0.001) + 50;
    for (int k = 0; k < n; ++k) f.step(u);
    ASSERT_EQ(f.value(), u) << "trial " << trial << " from " << from << " u " << u;
    ASSERT_EQ(f.derivative(), R(0)) << "trial " << trial;
  }
}

// Clean steps between random levels with random parameters, starting from rest: the output moves
// monotonically from the old level to the new one and never passes it.
TYPED_TEST(Properties, NoOvershootOnCleanSteps) {
  using R = TypeParam;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> level(-100.0, 100.0), logF(0.0, 4.0), alpha(1.0, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    const R F = R(std::pow(10.0, logF(rng)));
    qsmf::Filter<R> f{{F, R(alpha(rng)), R(0.001)}};
    const R from = R(level(rng)), to = R(level(rng));
    f.reset(from);
    R prev = from;
    for (int k = 0; k < 20000; ++k) {
      const R y = f.step(to);
      ASSERT_TRUE(to >= from ? (y >= prev && y <= to) : (y <= prev && y >= to))
          << "trial " << trial << " F=" << F << " from " << from << " to " << to << " k=" << k
          << " y=" << y << " prev=" << prev;
      prev = y;
    }
  }
}

std::vector<double> noisy_signal(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::bernoulli_distribution impulse(0.02);
  std::uniform_real_distribution<double> height(-20.0, 20.0);
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k) {
    u[k] = 3.0 * std::sin(0.004 * double(k)) + noise(rng) + (impulse(rng) ? height(rng) : 0.0);
  }
  return u;
}

// Splitting the input between two calls, copying the filter, or continuing from a copy of its
// State with the free step() changes nothing: the state is exactly (x1, v = x2 T).
TYPED_TEST(Properties, StateCarriesOverBitForBit) {
  using R = TypeParam;
  const auto u = noisy_signal(4000, 11);
  const qsmf::Params<R> p{R(200), R(4), R(0.001)};
  const qsmf::Coeffs<R> k{p};
  qsmf::Filter<R> whole{p};
  std::vector<R> y_whole;
  for (double v : u) y_whole.push_back(whole.step(R(v)));

  for (const size_t split : {size_t(1), size_t(137), size_t(2000), size_t(3999)}) {
    qsmf::Filter<R> first{p};
    size_t k_ = 0;
    for (; k_ < split; ++k_) ASSERT_TRUE(same_bits(first.step(R(u[k_])), y_whole[k_]));
    qsmf::Filter<R> copy = first;          // a copy of the filter
    qsmf::State<R> state = first.state();  // its state, stepped with the shared coefficients
    for (; k_ < u.size(); ++k_) {
      ASSERT_TRUE(same_bits(copy.step(R(u[k_])), y_whole[k_]))
          << "copy, split " << split << " k " << k_;
      ASSERT_TRUE(same_bits(qsmf::step(k, state, R(u[k_])), y_whole[k_]))
          << "state, split " << split << " k " << k_;
      ASSERT_TRUE(same_bits(first.step(R(u[k_])), y_whole[k_])) << "continued, split " << split;
    }
    EXPECT_TRUE(same_bits(copy.derivative(), whole.derivative()));
  }
}

// Largest |a - b| / (eps * S) over the run, S = the largest |u| or output seen.
template <class R> struct Drift {
  double worst = 0, scale = 1e-300;
  void add(double u, R a, R b) {
    scale = std::max({scale, std::fabs(u), std::fabs(double(a))});
    const double e =
        std::fabs(double(a) - double(b)) / (double(std::numeric_limits<R>::epsilon()) * scale);
    worst = std::max(worst, e);
  }
};

// A fresh filter given the state by reset(value(), derivative()) continues as the original to
// within rounding: the state keeps v = x2 T, and x2 -> v rounds once (about 15 % of float values
// do not survive (v / T) * T exactly), after which the two runs differ as two roundings of the
// same trajectory do (golden test: up to ~90 eps S while coasting). Measured here: 5 of 42
// (float) and 4 of 42 (double) restarts change v in its last bit, and x1 then stays equal
// (0 eps S): the clamps absorb a 1-ulp difference of v. Bound 32 eps S.
TYPED_TEST(Properties, ResetWithValueAndDerivativeContinuesWithinRounding) {
  using R = TypeParam;
  const auto u = noisy_signal(4000, 11);
  const qsmf::Params<R> p{R(200), R(4), R(0.001)};
  double worst = 0;
  int inexact = 0, splits = 0;  // restarts whose v did not survive the round trip exactly
  for (size_t split = 1; split < u.size(); split += 97, ++splits) {
    qsmf::Filter<R> first{p};
    size_t k = 0;
    for (; k < split; ++k) first.step(R(u[k]));
    qsmf::Filter<R> fresh{p};
    fresh.reset(first.value(), first.derivative());
    EXPECT_TRUE(same_bits(fresh.value(), first.value()));
    if (!same_bits(fresh.state().v, first.state().v)) ++inexact;
    Drift<R> d;
    for (; k < u.size(); ++k) d.add(u[k], fresh.step(R(u[k])), first.step(R(u[k])));
    worst = std::max(worst, d.worst);
  }
  std::printf(
      "[reset] %s: %d of %d restarts changed v in the last bit; max |x1 - x1_continued| = "
      "%.2f eps*S\n",
      sizeof(R) == 4 ? "float" : "double", inexact, splits, worst);
  EXPECT_GT(inexact, 0) << "no restart exercised the rounding of x2 -> v";
  EXPECT_LE(worst, 32.0);
}

// Channels sharing one Coeffs through the free step() behave as separate filters.
TYPED_TEST(Properties, SharedCoefficientChannels) {
  using R = TypeParam;
  const qsmf::Params<R> p{R(150), R(3), R(0.002)};
  const qsmf::Coeffs<R> k{p};
  qsmf::State<R> s[3]{};
  qsmf::Filter<R> f[3]{qsmf::Filter<R>{p}, qsmf::Filter<R>{p}, qsmf::Filter<R>{p}};
  const auto u = noisy_signal(3000, 5);
  for (size_t i = 0; i < u.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const R in = R(u[i] * double(c + 1));
      ASSERT_TRUE(same_bits(qsmf::step(k, s[c], in), f[c].step(in)));
      ASSERT_TRUE(same_bits(qsmf::derivative(k, s[c]), f[c].derivative()));
    }
  }
}

// u -> -u gives x -> -x exactly (up to the sign of zero): the step is odd in (x1, x2, u) (sqrt of the same |d|, gsat with
// mirrored bounds), so no rounding can break the symmetry.
TYPED_TEST(Properties, SymmetricUnderNegation) {
  using R = TypeParam;
  for (const double alpha : {1.0, 4.0, 2.5}) {
    qsmf::Filter<R> pos{{R(200), R(alpha), R(0.001)}}, neg{{R(200), R(alpha), R(0.001)}};
    pos.reset(R(0.25), R(-1.5));
    neg.reset(R(-0.25), R(1.5));
    for (double v : noisy_signal(5000, 3)) {
      const R a = pos.step(R(v)), b = neg.step(R(-v));
      // == rather than bits: x - x is +0 in both filters, so a zero is +0 on both sides.
      ASSERT_EQ(a, -b);
      ASSERT_EQ(pos.derivative(), -neg.derivative());
    }
  }
}

// step(u, T) computes c and 1/T by the same expressions as Coeffs, so it is step(u) bit for bit,
// for random parameters and inputs, in float and in double.
TYPED_TEST(Properties, StepWithPeriodEqualsStepBitForBit) {
  using R = TypeParam;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> logF(-1.0, 5.0), alpha(1.0, 8.0), logT(-5.0, -1.0),
      amp(-1e4, 1e4);
  for (int trial = 0; trial < 300; ++trial) {
    const qsmf::Params<R> p{R(std::pow(10.0, logF(rng))), R(alpha(rng)),
                            R(std::pow(10.0, logT(rng)))};
    ASSERT_EQ(qsmf::check(p), qsmf::Status::ok);
    qsmf::Filter<R> a{p}, b{p};
    const double scale = std::pow(10.0, double(trial % 7) - 3.0);
    for (int k = 0; k < 1000; ++k) {
      const R u = R(amp(rng) * scale * ((k / 100) % 2 ? 1.0 : 0.01));
      ASSERT_TRUE(same_bits(a.step(u), b.step(u, p.T))) << "trial " << trial << " k " << k;
      ASSERT_TRUE(same_bits(a.derivative(), b.derivative()));
    }
  }
}

// A period different from T behaves as the filter built with that period, to within rounding:
// step(u, dt) on a filter with parameter T converts its v = x2 T to x2 dt and back (two roundings
// a step that a filter with parameter dt does not make), so the two differ as two roundings of the
// same trajectory do. (The golden test checks jittered dt against the Python reference evaluated
// with each dt.) Measured: at most 1.5 eps S (float) and 1.3 eps S (double) on this signal; bound
// 64, as for the golden vectors.
TYPED_TEST(Properties, StepWithOtherPeriodTracksFilterWithThatPeriod) {
  using R = TypeParam;
  double worst = 0;
  for (const double dt : {0.0005, 0.0013, 0.004, 0.02}) {
    qsmf::Filter<R> a{{R(200), R(4), R(0.001)}}, b{{R(200), R(4), R(dt)}};
    Drift<R> d;
    for (double v : noisy_signal(2000, 8)) {
      d.add(v, a.step(R(v), R(dt)), b.step(R(v)));
      ASSERT_TRUE(std::isfinite(a.derivative()));
    }
    worst = std::max(worst, d.worst);
  }
  std::printf("[dt] %s: max |x1(step(u, dt)) - x1(Filter{dt})| = %.2f eps*S\n",
              sizeof(R) == 4 ? "float" : "double", worst);
  EXPECT_LE(worst, 64.0);
}

}  // namespace
