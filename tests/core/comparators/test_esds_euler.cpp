// EsdsEuler<R> and EsdsRk4<R>: against independent forward-Euler and RK4 integrations of ESDS
// (1)-(2) in Python, and the paper's point: explicit integration chatters and overshoots where
// algorithm (21) does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "carry_over.hpp"
#include "golden.hpp"
#include "qsmf/comparators/esds_euler.hpp"
#include "qsmf/comparators/esds_rk4.hpp"
#include "qsmf/filter.hpp"

namespace {

using qsmf::EsdsEuler;
using qsmf::Params;
using qsmf::test::load_golden;

static_assert(std::is_trivially_copyable_v<EsdsEuler<float>>);

template <class Filt> void check_golden(const std::string& stem) {
  for (int i = 0; i < 3; ++i) {
    const auto g = load_golden(stem + std::to_string(i) + ".txt");
    Filt f{{g.params[0], 1.0, g.params[1]}};  // from rest at 0, as the reference
    std::size_t k = 0;
    for (const auto& r : g.rows) {
      // The same IEEE operations in the same order: the same bits, even through sgn() switching.
      ASSERT_EQ(f.step(r[0]), r[1]) << "case " << i << " sample " << k;
      ASSERT_EQ(f.derivative(), r[2]) << "case " << i << " sample " << k;
      ++k;
    }
  }
}

TEST(EsdsEuler, MatchesAnIndependentForwardEuler) {
  check_golden<EsdsEuler<double>>("esds_euler_");
}
TEST(EsdsRk4, MatchesAnIndependentRungeKutta) { check_golden<qsmf::EsdsRk4<double>>("esds_rk4_"); }

// Sign changes of x2 and the largest |x1 - u| over samples [from, n) of a unit step from rest.
template <class Filt, class R>
void step_response(Filt f, int from, int n, int* flips, R* dev, R* peak) {
  *flips = 0;
  *dev = R(0);
  *peak = R(0);
  R prev = R(0);
  for (int k = 0; k < n; ++k) {
    const R y = f.step(R(1));
    const R v = f.derivative();
    *peak = y > *peak ? y : *peak;
    if (k >= from) {
      if ((prev > R(0) && v < R(0)) || (prev < R(0) && v > R(0))) ++*flips;
      const R d = y > R(1) ? y - R(1) : R(1) - y;
      *dev = d > *dev ? d : *dev;
    }
    if (v != R(0)) prev = v;
  }
}

// F = 200, T = 1 ms, unit step: the continuous system settles in 2 sqrt(1/F) = 0.14 s. After
// 0.5 s forward Euler still chatters around u, x2 switching sign again and again, while the
// backward-Euler filter sits exactly at (u, 0): the paper's Fig. 4 against Fig. 10.
template <class R> void check_chatter() {
  const Params<R> p{R(200), R(4), R(0.001)};
  int flips_e = 0, flips_q = 0, flips_be = 0, flips_rk = 0;
  R dev_e{}, dev_q{}, dev_be{}, dev_rk{}, peak_e{}, peak_q{}, peak_be{}, peak_rk{};
  step_response(EsdsEuler<R>{p}, 500, 2000, &flips_e, &dev_e, &peak_e);
  step_response(qsmf::EsdsRk4<R>{p}, 500, 2000, &flips_rk, &dev_rk, &peak_rk);
  step_response(qsmf::Filter<R>{p}, 500, 2000, &flips_q, &dev_q, &peak_q);
  step_response(qsmf::Filter<R>{qsmf::esds_be_params(R(200), R(0.001))}, 500, 2000, &flips_be,
                &dev_be, &peak_be);
  EXPECT_GE(flips_e, 100) << "forward Euler keeps chattering";
  EXPECT_GT(dev_e, R(0));
  EXPECT_GE(flips_rk, 100) << "so does RK4: the right-hand side is discontinuous";
  EXPECT_GT(dev_rk, R(0));
  EXPECT_EQ(flips_q, 0) << "algorithm (21) does not chatter";
  EXPECT_EQ(flips_be, 0) << "ESDS-BE (22) does not chatter either";
  EXPECT_LE(dev_q, R(1e-6));
  // And it overshoots a clean step, which (21) does not.
  EXPECT_GT(peak_e, R(1));
  EXPECT_GT(peak_rk, R(1));
  EXPECT_LE(peak_q, R(1));
}

TEST(EsdsEuler, ChattersAtRestWhereTheBackwardEulerFilterDoesNot) {
  check_chatter<double>();
  check_chatter<float>();
}

TEST(EsdsEuler, EsdsBeParamsAreAlphaOne) {
  constexpr Params<double> p = qsmf::esds_be_params(200.0, 0.001);
  static_assert(p.F == 200.0 && p.alpha == 1.0 && p.T == 0.001);
  EXPECT_EQ(qsmf::check(p), qsmf::Status::ok);
}

TEST(EsdsEuler, RejectsNonFiniteSamplesAndHolds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EsdsEuler<double> clean{{200.0, 1.0, 1e-3}};
  EsdsEuler<double> dirty{{200.0, 1.0, 1e-3}};
  uint32_t refused = 0;
  for (int k = 0; k < 800; ++k) {
    const double u = k > 100 ? 1.0 : 0.0;
    if (k % 41 == 3) {
      const double held = dirty.value();
      EXPECT_EQ(dirty.step(k % 2 ? nan : -std::numeric_limits<double>::infinity()), held);
      ++refused;
    }
    ASSERT_EQ(dirty.step(u), clean.step(u)) << "sample " << k;
  }
  EXPECT_EQ(dirty.rejected(), refused);
}

TEST(EsdsEuler, HugeInputsKeepTheStateFinite) {
  EsdsEuler<float> f{{1e36f, 1.0f, 1.0f}};  // x2 changes by 1e36 per step: x1 overflows
  const float big = std::numeric_limits<float>::max() / 4.0f;
  for (int k = 0; k < 5000; ++k) {
    f.step((k / 100) % 2 ? big : -big);
    ASSERT_TRUE(std::isfinite(f.value())) << k;
    ASSERT_TRUE(std::isfinite(f.derivative())) << k;
  }
  EXPECT_GT(f.saturated(), 0u);
}

TEST(EsdsEuler, StateCarriesOverASplitInput) {
  std::vector<double> u;
  for (int k = 0; k < 1000; ++k) u.push_back((k > 200 ? 1.0 : 0.0) + 0.01 * std::sin(0.3 * k));
  qsmf::test::expect_split_equals_whole(EsdsEuler<double>{{200.0, 4.0, 1e-3}}, u, 555);
  qsmf::test::expect_split_equals_whole(qsmf::EsdsRk4<double>{{200.0, 4.0, 1e-3}}, u, 555);
}

TEST(EsdsRk4, RejectsNonFiniteSamplesAndKeepsTheStateFinite) {
  qsmf::EsdsRk4<double> clean{{200.0, 1.0, 1e-3}};
  qsmf::EsdsRk4<double> dirty{{200.0, 1.0, 1e-3}};
  for (int k = 0; k < 500; ++k) {
    if (k % 29 == 1) {
      const double held = dirty.value();
      EXPECT_EQ(dirty.step(std::numeric_limits<double>::quiet_NaN()), held);
    }
    ASSERT_EQ(dirty.step(k > 50 ? 1.0 : 0.0), clean.step(k > 50 ? 1.0 : 0.0)) << k;
  }
  EXPECT_EQ(dirty.rejected(), 18u);
  qsmf::EsdsRk4<float> f{{1e36f, 1.0f, 1.0f}};
  const float big = std::numeric_limits<float>::max() / 4.0f;
  for (int k = 0; k < 3000; ++k) {
    f.step((k / 100) % 2 ? big : -big);
    ASSERT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative())) << k;
  }
  EXPECT_GT(f.saturated(), 0u);
  f.reset(1.0f, 2.0f);
  EXPECT_EQ(f.value(), 1.0f);
  EXPECT_EQ(f.derivative(), 2.0f);
}

TEST(EsdsEuler, ResetSetsTheState) {
  EsdsEuler<double> f{{200.0, 1.0, 1e-3}};
  f.reset(2.0, -3.0);
  EXPECT_EQ(f.value(), 2.0);
  EXPECT_EQ(f.derivative(), -3.0);
  EXPECT_EQ(f.step(0.0), 2.0 - 3e-3);  // x1(k) = x1(k-1) + T x2(k-1)
  f.reset(std::numeric_limits<double>::infinity());
  EXPECT_EQ(f.value(), 0.0);
}

}  // namespace
