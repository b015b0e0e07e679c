// OneEuro<R>: against an independent Python implementation written from the paper's pseudocode,
// and the behaviour the filter is designed for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "carry_over.hpp"
#include "golden.hpp"
#include "qsmf/comparators/one_euro.hpp"

namespace {

using qsmf::OneEuro;
using qsmf::OneEuroParams;
using qsmf::Status;
using qsmf::test::load_golden;
using qsmf::test::max_abs;

static_assert(std::is_trivially_copyable_v<OneEuro<float>>);

constexpr int kCases = 4;

template <class R>
void check_golden(int i, double rel_value, double rel_speed, double rel_derivative) {
  const auto g = load_golden("one_euro_" + std::to_string(i) + ".txt");
  const OneEuroParams<R> p{R(g.params[0]), R(g.params[1]), R(g.params[2]), R(g.params[3])};
  ASSERT_EQ(qsmf::check(p), Status::ok);
  OneEuro<R> f{p};
  f.reset(R(g.rows[0][0]));  // the paper's first sample: x = u, dx = 0
  const double T = g.params[3];
  const double su = max_abs(g.column(0));
  const double ss = max_abs(g.column(2));
  double sd = 0, ev = 0, es = 0, ed = 0, prev = g.rows[0][0];
  for (const auto& r : g.rows) {
    ev = std::fmax(ev, std::fabs(double(f.step(R(r[0]))) - r[1]));
    es = std::fmax(es, std::fabs(double(f.speed()) - r[2]));
    const double d = (r[1] - prev) / T;  // the reference output's backward difference
    ed = std::fmax(ed, std::fabs(double(f.derivative()) - d));
    sd = std::fmax(sd, std::fabs(d));
    prev = r[1];
  }
  std::printf(
      "one-euro %s case %d: max |x - ref| = %.3g (scale %.3g), |speed - ref| = %.3g (scale %.3g), "
      "|derivative - ref| = %.3g (scale %.3g)\n",
      sizeof(R) == 4 ? "float" : "double", i, ev, su, es, ss, ed, sd);
  EXPECT_LE(ev, rel_value * su) << "case " << i;
  EXPECT_LE(es, rel_speed * ss) << "case " << i;
  EXPECT_LE(ed, rel_derivative * sd) << "case " << i;
}

TEST(OneEuro, MatchesThePapersPseudocode) {
  for (int i = 0; i < kCases; ++i) {
    check_golden<double>(i, 1e-12, 1e-10, 1e-9);
    // float: differences of two outputs over T cancel, 2^-24 |x| / T of noise each.
    check_golden<float>(i, 1e-6, 1e-5, 1e-4);
  }
}

// beta = 0: a plain exponential smoother with alpha = 1/(1 + 1/(2 pi fc T)); its step response
// is 1 - (1 - alpha)^k.
TEST(OneEuro, WithoutBetaItIsAnExponentialSmoother) {
  const double fc = 2.0, T = 1e-3;
  OneEuro<double> f{{fc, 0.0, 1.0, T}};
  const double alpha = 1.0 / (1.0 + 1.0 / (2.0 * M_PI * fc * T));
  for (int k = 1; k <= 2000; ++k) {
    const double y = f.step(1.0);
    EXPECT_NEAR(y, 1.0 - std::pow(1.0 - alpha, k), 1e-12) << k;
  }
}

// The point of the filter: with speed the cutoff rises, so a ramp is tracked with less lag than
// with beta = 0, while a resting noisy signal is smoothed as much.
TEST(OneEuro, SpeedRaisesTheCutoff) {
  const double T = 1e-3;
  OneEuro<double> slow{{1.0, 0.0, 1.0, T}};
  OneEuro<double> fast{{1.0, 0.05, 1.0, T}};
  for (int k = 0; k < 3000; ++k) {
    slow.step(2.0 * k * T);  // a ramp of 2 units/s
    fast.step(2.0 * k * T);
  }
  const double u = 2.0 * 2999 * T;
  EXPECT_LT(u - fast.value(), 0.5 * (u - slow.value()));
  EXPECT_NEAR(fast.derivative(), 2.0, 1e-3);  // the velocity settles at the slope
  EXPECT_GT(fast.speed(), 2.0);  // the speed signal includes the lag (see one_euro.hpp)
}

TEST(OneEuro, ValidateTable) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Row {
    double mc, beta, dc, T;
    Status want;
  };
  const Row rows[] = {
      {1.0, 0.007, 1.0, 1e-3, Status::ok},           {1.0, 0.0, 1.0, 1e-3, Status::ok},
      {499.0, 1.0, 499.0, 1e-3, Status::ok},         {1.0, 0.007, 1.0, 0.0, Status::bad_T},
      {1.0, 0.007, 1.0, -1.0, Status::bad_T},        {1.0, 0.007, 1.0, nan, Status::bad_T},
      {0.0, 0.007, 1.0, 1e-3, Status::bad_cutoff},   {nan, 0.007, 1.0, 1e-3, Status::bad_cutoff},
      {500.0, 0.007, 1.0, 1e-3, Status::bad_cutoff}, {1.0, 0.007, 0.0, 1e-3, Status::bad_cutoff},
      {1.0, 0.007, inf, 1e-3, Status::bad_cutoff},   {1.0, -0.1, 1.0, 1e-3, Status::bad_param},
      {1.0, nan, 1.0, 1e-3, Status::bad_param},      {1.0, inf, 1.0, 1e-3, Status::bad_param},
  };
  for (const auto& r : rows) {
    EXPECT_EQ(qsmf::check(OneEuroParams<double>{r.mc, r.beta, r.dc, r.T}), r.want)
        << r.mc << " " << r.beta << " " << r.dc << " " << r.T;
  }
  EXPECT_EQ(qsmf::check(OneEuroParams<float>{1.0f, 0.007f, 1.0f, 1e-3f}), Status::ok);
}

TEST(OneEuro, RejectsNonFiniteSamplesAndHolds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  OneEuro<double> clean{{1.0, 0.01, 1.0, 1e-3}};
  OneEuro<double> dirty{{1.0, 0.01, 1.0, 1e-3}};
  uint32_t refused = 0;
  for (int k = 0; k < 700; ++k) {
    const double u = std::sin(0.01 * k);
    if (k % 31 == 2) {
      const double held = dirty.value();
      EXPECT_EQ(dirty.step(k % 2 ? nan : std::numeric_limits<double>::infinity()), held);
      ++refused;
    }
    ASSERT_EQ(dirty.step(u), clean.step(u)) << "sample " << k;
    ASSERT_EQ(dirty.speed(), clean.speed());
  }
  EXPECT_EQ(dirty.rejected(), refused);
}

// Samples near the accepted limit with a small T overflow the raw derivative; it is clamped and
// counted, and the state never becomes Inf or NaN.
TEST(OneEuro, HugeSamplesKeepTheStateFinite) {
  OneEuro<float> f{{1.0f, 1.0f, 1.0f, 1e-4f}};
  const float big = std::numeric_limits<float>::max() / 4.0f;
  for (int k = 0; k < 5000; ++k) {
    const float y = f.step(k % 2 ? big : -big);
    ASSERT_TRUE(std::isfinite(y)) << k;
    ASSERT_TRUE(std::isfinite(f.speed())) << k;
  }
  EXPECT_GT(f.saturated(), 0u);
}

TEST(OneEuro, StateCarriesOverASplitInput) {
  std::vector<float> u;
  for (int k = 0; k < 900; ++k) u.push_back(std::sin(0.02f * float(k)) + (k > 400 ? 1.0f : 0.0f));
  qsmf::test::expect_split_equals_whole(OneEuro<float>{{1.0f, 0.007f, 1.0f, 1e-3f}}, u, 451);
}

TEST(OneEuro, ResetSetsValueAndDerivative) {
  OneEuro<double> f{{1.0, 0.007, 1.0, 1e-3}};
  f.reset(4.0, 0.5);
  EXPECT_EQ(f.value(), 4.0);
  EXPECT_NEAR(f.derivative(), 0.5, 1e-9);
  EXPECT_EQ(f.speed(), 0.5);
  f.reset(-1.0);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(f.step(-1.0), -1.0);
  EXPECT_EQ(f.derivative(), 0.0);
}

}  // namespace
