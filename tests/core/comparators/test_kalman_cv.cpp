// KalmanCV<R>: against the constant-velocity Kalman filter in matrix form with its steady-state
// gain from scipy's discrete Riccati solver (make_golden.py), and the alpha-beta tracker's known
// properties (ramp tracking, its noise variance ratio, Kalata's relation).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "carry_over.hpp"
#include "golden.hpp"
#include "qsmf/comparators/kalman_cv.hpp"

namespace {

using qsmf::KalmanCV;
using qsmf::Status;
using qsmf::test::load_golden;
using qsmf::test::max_abs;
using P = qsmf::KalmanCVParams<double>;
using Pf = qsmf::KalmanCVParams<float>;

static_assert(std::is_trivially_copyable_v<KalmanCV<float>>);
static_assert(std::is_same_v<KalmanCV<double>::params_type, P>);

// Setup is constexpr, so firmware can check its parameters at compile time.
constexpr KalmanCV<float> kConstexpr{Pf::from_ratio(1000.0f, 1e-3f)};
static_assert(kConstexpr.status() == Status::ok);
static_assert(KalmanCV<float>::check(Pf::from_ratio(-1.0f, 1e-3f)) == Status::bad_param);
static_assert(KalmanCV<double>::check(P::from_gains(0.5, 0.1, 1e-3)) == Status::ok);

constexpr int kCases = 8;

template <class R> KalmanCV<R> from_golden(const qsmf::test::Golden& g) {
  using Pr = qsmf::KalmanCVParams<R>;
  const R T = R(g.params[3]);
  return g.params[0] > 0 ? KalmanCV<R>{Pr::from_ratio(R(g.params[0]), T)}
                         : KalmanCV<R>{Pr::from_gains(R(g.params[1]), R(g.params[2]), T)};
}

template <class R> void check_golden(int i, double rel_gain, double rel_value, double rel_deriv) {
  const auto g = load_golden("kalman_cv_" + std::to_string(i) + ".txt");
  KalmanCV<R> f = from_golden<R>(g);
  ASSERT_EQ(f.status(), Status::ok) << "case " << i;
  // Kalata's closed form against the Riccati solution.
  EXPECT_NEAR(double(f.gains().alpha), g.params[1], rel_gain * g.params[1]) << "case " << i;
  EXPECT_NEAR(double(f.gains().beta), g.params[2], rel_gain * g.params[2]) << "case " << i;
  const double T = g.params[3];
  const double su = max_abs(g.column(2)), sd = max_abs(g.column(3));
  double ev = 0, ed = 0;
  for (const auto& r : g.rows) {
    const double y = r[1] == T ? double(f.step(R(r[0]))) : double(f.step(R(r[0]), R(r[1])));
    ev = std::fmax(ev, std::fabs(y - r[2]));
    ed = std::fmax(ed, std::fabs(double(f.derivative()) - r[3]));
  }
  std::printf(
      "kalman-cv %s case %d: max |x1 - ref| = %.3g (scale %.3g), |x2 - ref| = %.3g (scale %.3g)\n",
      sizeof(R) == 4 ? "float" : "double", i, ev, su, ed, sd);
  EXPECT_LE(ev, rel_value * su) << "case " << i;
  EXPECT_LE(ed, rel_deriv * sd) << "case " << i;
  EXPECT_EQ(f.rejected(), 0u);
}

TEST(KalmanCV, MatchesTheRiccatiSteadyStateKalmanFilter) {
  for (int i = 0; i < kCases; ++i) {
    check_golden<double>(i, 1e-9, 1e-9, 1e-8);
    // float: the velocity is a sum of beta r over thousands of steps, 2^-24 of its scale each.
    check_golden<float>(i, 1e-6, 2e-5, 1e-4);
  }
}

// The overflow argument of kalman_cv.hpp rests on these sums (the script's grid of the domain).
TEST(KalmanCV, ImpulseResponseSumsAreWhatTheHeaderStates) {
  const auto g = load_golden("kalman_cv_bounds.txt");
  ASSERT_EQ(g.rows.at(0).size(), 6u);
  EXPECT_GE(g.params.at(0), 300.0);  // grid points
  EXPECT_LE(g.rows[0][0], 2.9);
  EXPECT_LE(g.rows[0][3], 4094.0);
}

TEST(KalmanCV, KalataRelationHolds) {
  for (const double ratio : {1.0, 30.0, 1e3, 1e5, 1e7, 0.9999999e9}) {
    const double T = 1e-3, lambda = ratio * T * T;
    const KalmanCV<double> f{P::from_ratio(ratio, T)};
    ASSERT_EQ(f.status(), Status::ok) << ratio;
    const auto [a, b] = f.gains();
    EXPECT_NEAR(b * b / (1.0 - a), lambda * lambda, 1e-9 * lambda * lambda) << ratio;
    EXPECT_GT(a, 0.0);
    EXPECT_LT(a, 1.0);
  }
}

// The CV model tracks a ramp without lag once settled: value == ramp, derivative == slope.
TEST(KalmanCV, TracksARampExactlyOnceSettled) {
  for (const double ratio : {100.0, 1e4, 1e6}) {
    KalmanCV<double> f{P::from_ratio(ratio, 1e-3)};
    const double slope = 3.0;
    for (int k = 0; k < 40000; ++k) f.step(0.5 + slope * k * 1e-3);
    EXPECT_NEAR(f.value(), 0.5 + slope * 39999 * 1e-3, 1e-9) << ratio;
    EXPECT_NEAR(f.derivative(), slope, 1e-7) << ratio;
  }
}

// White noise of variance 1 in, the position's variance out: the alpha-beta tracker's
// variance reduction ratio (2 a^2 + 2 b - 3 a b) / (a (4 - 2 a - b)) (Kalata 1984).
TEST(KalmanCV, NoiseVarianceMatchesTheAlphaBetaFormula) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const double ratio : {1e3, 1e5, 1e7}) {
    KalmanCV<double> f{P::from_ratio(ratio, 1e-3)};
    const auto [a, b] = f.gains();
    const double want = (2 * a * a + 2 * b - 3 * a * b) / (a * (4 - 2 * a - b));
    for (int k = 0; k < 20000; ++k) f.step(n(rng));
    double s = 0;
    const int N = 400000;
    for (int k = 0; k < N; ++k) {
      const double y = f.step(n(rng));
      s += y * y;
    }
    EXPECT_NEAR(s / N, want, 0.05 * want) << ratio;
  }
}

TEST(KalmanCV, StepOverTheOwnPeriodIsStepBitForBit) {
  KalmanCV<float> a{Pf::from_ratio(1e4f, 1e-3f)}, b = a;
  for (int k = 0; k < 500; ++k) {
    const float u = std::sin(0.01f * float(k)) + (k % 50 == 0 ? 2.0f : 0.0f);
    ASSERT_EQ(a.step(u), b.step(u, 1e-3f)) << k;
    ASSERT_EQ(a.derivative(), b.derivative()) << k;
  }
}

// Over dt = n T with a ratio, the gains are those of Lambda = ratio dt^2: a step of 2T equals a
// filter at period 2T from the same state (its own T).
TEST(KalmanCV, ElapsedTimeStepUsesTheGainsOfThatPeriod) {
  KalmanCV<double> a{P::from_ratio(1e4, 1e-3)};
  KalmanCV<double> b{P::from_ratio(1e4, 2e-3)};
  a.reset(1.0, 5.0);
  b.reset(1.0, 5.0);
  EXPECT_NEAR(a.step(1.3, 2e-3), b.step(1.3), 1e-14);
  EXPECT_NEAR(a.derivative(), b.derivative(), 1e-11);
}

TEST(KalmanCV, CheckTable) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Row {
    P p;
    Status want;
  };
  const Row rows[] = {
      {P::from_ratio(1e3, 1e-3), Status::ok},
      {P::from_ratio(0.9999999e9, 1e-3), Status::ok},  // Lambda just below 1000, the largest
      {P::from_ratio(1.0001e9, 1e-3), Status::bad_param},
      {P::from_ratio(1.0000001e-14, 1e-3), Status::ok},  // Lambda just above 1e-20
      {P::from_ratio(0.99e-14, 1e-3), Status::bad_param},
      {P::from_ratio(0.0, 1e-3), Status::bad_param},
      {P::from_ratio(-1.0, 1e-3), Status::bad_param},
      {P::from_ratio(nan, 1e-3), Status::bad_param},
      {P::from_ratio(inf, 1e-3), Status::bad_param},
      {P::from_ratio(1e3, 0.0), Status::bad_T},
      {P::from_ratio(1e3, -1e-3), Status::bad_T},
      {P::from_ratio(1e3, nan), Status::bad_T},
      {P::from_ratio(1e3, inf), Status::bad_T},
      {P::from_ratio(1e3, 1e-320), Status::bad_T},  // 1/T overflows
      {P{1e3, 0.5, 0.1, 1e-3}, Status::bad_param},  // both a ratio and gains
      {P::from_gains(0.5, 0.1, 1e-3), Status::ok},
      {P::from_gains(1.0, 2.0 - 1.0 / 1024, 1e-3), Status::ok},
      {P::from_gains(1.0, 2.0 - 1.0 / 2048, 1e-3), Status::bad_param},
      {P::from_gains(1.0001, 0.1, 1e-3), Status::bad_param},
      {P::from_gains(0.0, 0.1, 1e-3), Status::bad_param},
      {P::from_gains(0.5, 0.0, 1e-3), Status::bad_param},
      {P::from_gains(0.5, -0.1, 1e-3), Status::bad_param},
      {P::from_gains(nan, 0.1, 1e-3), Status::bad_param},
      {P::from_gains(0.5, nan, 1e-3), Status::bad_param},
      // 4 (1 - sqrt(1 - 0.19))^2 = 0.04: the damping limit
      {P::from_gains(0.19, 0.0399, 1e-3), Status::ok},
      {P::from_gains(0.19, 0.0401, 1e-3), Status::bad_param},
  };
  for (const auto& r : rows)
    EXPECT_EQ(KalmanCV<double>::check(r.p), r.want)
        << r.p.ratio << " " << r.p.alpha << " " << r.p.beta << " " << r.p.T;
}

TEST(KalmanCV, ARefusedFilterIsInert) {
  KalmanCV<float> f{Pf::from_ratio(-5.0f, 1e-3f)};
  EXPECT_EQ(f.status(), Status::bad_param);
  f.reset(3.0f, 1.0f);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(f.step(float(k)), 0.0f);
    EXPECT_EQ(f.step(1.0f, 2e-3f), 0.0f);
    EXPECT_EQ(f.derivative(), 0.0f);
  }
}

TEST(KalmanCV, RefusesBadSamplesAndHolds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double big = KalmanCV<double>::max_sample * 1.0000001;
  KalmanCV<double> clean{P::from_ratio(1e5, 1e-3)}, dirty = clean;
  uint32_t refused = 0;
  for (int k = 0; k < 800; ++k) {
    const double u = std::sin(0.01 * k);
    if (k % 37 == 3) {
      const double held = dirty.value(), d = dirty.derivative();
      for (const double bad : {nan, inf, -inf, big, -big}) {
        EXPECT_EQ(dirty.step(bad), held);
        ++refused;
      }
      for (const double dt : {0.0, -1e-3, nan, inf, 1e-3 * 65537.0, 1e-3 / 65537.0}) {
        EXPECT_EQ(dirty.step(u, dt), held) << dt;
        ++refused;
      }
      EXPECT_EQ(dirty.derivative(), d);
    }
    ASSERT_EQ(dirty.step(u), clean.step(u)) << "sample " << k;
    ASSERT_EQ(dirty.derivative(), clean.derivative());
  }
  EXPECT_EQ(dirty.rejected(), refused);
  dirty.step(KalmanCV<double>::max_sample);  // the limit itself is taken
  EXPECT_EQ(dirty.rejected(), refused);
}

// The oscillating corner of the domain and the extremes of range and dt: never Inf or NaN.
TEST(KalmanCV, ExtremeSamplesKeepTheStateFinite) {
  const float m = KalmanCV<float>::max_sample;
  for (const Pf& p : {Pf::from_gains(1.0f, 2.0f - 1.0f / 1024, 1e-3f),
                      Pf::from_ratio(0.999e9f, 1e-3f), Pf::from_gains(0.95f, 1.998f, 1e-3f)}) {
    KalmanCV<float> f{p};
    ASSERT_EQ(f.status(), Status::ok);
    f.reset(m, 4096.0f * m / 1e-3f * 0.999f);
    for (int k = 0; k < 200000; ++k) {
      const float u = (k / 3) % 2 ? m : -m;
      if (k % 1000 == 999)
        f.step(u, 1e-3f * 65536.0f);
      else
        f.step(u);
      ASSERT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative())) << k;
    }
  }
}

TEST(KalmanCV, StateCarriesOverASplitInput) {
  std::vector<float> u;
  for (int k = 0; k < 900; ++k) u.push_back(std::sin(0.02f * float(k)) + (k > 400 ? 1.0f : 0.0f));
  qsmf::test::expect_split_equals_whole(KalmanCV<float>{Pf::from_ratio(1e5f, 1e-3f)}, u, 451);
}

TEST(KalmanCV, ResetSetsValueAndDerivative) {
  KalmanCV<double> f{P::from_ratio(1e4, 1e-3)};
  f.reset(4.0, 0.5);
  EXPECT_EQ(f.value(), 4.0);
  EXPECT_NEAR(f.derivative(), 0.5, 1e-15);
  f.reset(-1.0);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(f.step(-1.0), -1.0);
  EXPECT_EQ(f.derivative(), 0.0);
  f.reset(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(f.value(), 0.0);
  EXPECT_EQ(f.derivative(), 0.0);
}

}  // namespace
