// VelocityStage<R>: qsmf's Filter and a KalmanCV on its x1, against the two run one after the
// other (bit for bit), its refusals, its range argument, and the point of it: a velocity closer
// to the truth than qsmf's x2 on noisy, impulsive data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "qsmf/velocity_stage.hpp"

namespace {

using qsmf::KalmanCV;
using qsmf::KalmanCVParams;
using qsmf::Params;
using qsmf::Status;
using qsmf::VelocityStage;
using qsmf::VelocityStageParams;

static_assert(std::is_trivially_copyable_v<VelocityStage<float>>);
constexpr VelocityStage<float> kConstexpr{{{200.0f, 4.0f, 1e-3f}, 3e4f}};
static_assert(kConstexpr.status() == Status::ok);
static_assert(VelocityStage<float>::check({{200.0f, 0.5f, 1e-3f}, 3e4f}) == Status::bad_alpha);

template <class R> std::vector<R> noisy_ramp(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.01);
  std::uniform_real_distribution<double> p(0.0, 1.0);
  std::vector<R> u;
  for (int k = 0; k < n; ++k) {
    double x = 0.5 * std::sin(2.0 * M_PI * 1.5 * k * 1e-3) + g(rng);
    if (p(rng) < 0.03) x += p(rng) < 0.5 ? 1.0 : -1.0;  // impulses
    u.push_back(R(x));
  }
  return u;
}

// The stage is exactly Filter, then KalmanCV::step on its output, for accepted samples.
template <class R> void expect_composition() {
  const Params<R> qp{R(200), R(4), R(1e-3)};
  VelocityStage<R> s{{qp, R(3e4)}};
  qsmf::Filter<R> f{qp};
  KalmanCV<R> k{KalmanCVParams<R>::from_ratio(R(3e4), R(1e-3))};
  const std::vector<R> u = noisy_ramp<R>(3000, 1);
  for (size_t i = 0; i < u.size(); ++i) {
    if (i % 5 == 3) {
      const R dt = R(1e-3) * R(1 + i % 3);
      const R y = f.step(u[i], dt);
      k.step(y, dt);
      ASSERT_EQ(s.step(u[i], dt), y) << i;
    } else {
      const R y = f.step(u[i]);
      k.step(y);
      ASSERT_EQ(s.step(u[i]), y) << i;
    }
    ASSERT_EQ(s.value(), f.value());
    ASSERT_EQ(s.derivative(), k.derivative()) << i;
  }
  EXPECT_EQ(s.rejected(), 0u);
}

TEST(VelocityStage, IsQsmfThenTheKalmanFilterBitForBit) {
  expect_composition<float>();
  expect_composition<double>();
}

TEST(VelocityStage, StepOverTheOwnPeriodIsStep) {
  VelocityStage<float> a{{{200.0f, 4.0f, 1e-3f}, 3e4f}}, b = a;
  for (const float u : noisy_ramp<float>(500, 2)) {
    ASSERT_EQ(a.step(u), b.step(u, 1e-3f));
    ASSERT_EQ(a.derivative(), b.derivative());
  }
}

TEST(VelocityStage, RefusesBadSamplesAndBadPeriodsAndHolds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double big = VelocityStage<double>::max_sample * 1.0000001;
  VelocityStage<double> clean{{{200.0, 4.0, 1e-3}, 3e4}}, dirty = clean;
  uint32_t refused = 0;
  const std::vector<double> u = noisy_ramp<double>(900, 3);
  for (size_t i = 0; i < u.size(); ++i) {
    if (i % 41 == 7) {
      const double held = dirty.value(), d = dirty.derivative();
      for (const double bad : {nan, inf, -inf, big, -big}) {
        EXPECT_EQ(dirty.step(bad), held);
        EXPECT_EQ(dirty.step(bad, 2e-3), held);
        refused += 2;
      }
      // qsmf's rule (not finite, not > 0) and the Kalman filter's (beyond 2^16 T).
      for (const double dt : {0.0, -1e-3, nan, inf, 1e-3 * 65537.0, 1e-3 / 65537.0}) {
        EXPECT_EQ(dirty.step(u[i], dt), held) << dt;
        ++refused;
      }
      EXPECT_EQ(dirty.derivative(), d);
    }
    ASSERT_EQ(dirty.step(u[i]), clean.step(u[i])) << i;
    ASSERT_EQ(dirty.derivative(), clean.derivative());
  }
  EXPECT_EQ(dirty.rejected(), refused);
}

TEST(VelocityStage, CheckNamesTheParameter) {
  using P = VelocityStageParams<double>;
  EXPECT_EQ(VelocityStage<double>::check(P{{200.0, 4.0, 1e-3}, 3e4}), Status::ok);
  EXPECT_EQ(VelocityStage<double>::check(P{{0.0, 4.0, 1e-3}, 3e4}), Status::bad_F);
  EXPECT_EQ(VelocityStage<double>::check(P{{200.0, 0.9, 1e-3}, 3e4}), Status::bad_alpha);
  EXPECT_EQ(VelocityStage<double>::check(P{{200.0, 4.0, -1.0}, 3e4}), Status::bad_T);
  EXPECT_EQ(VelocityStage<double>::check(P{{200.0, 4.0, 1e-3}, 0.0}), Status::bad_param);
  EXPECT_EQ(VelocityStage<double>::check(P{{200.0, 4.0, 1e-3}, 2e9}), Status::bad_param);
  EXPECT_EQ(VelocityStage<double>::check(P{{200.0, 4.0, 1e-3}, std::nan("")}), Status::bad_param);
}

TEST(VelocityStage, ARefusedStageIsInert) {
  for (const VelocityStageParams<float>& p :
       {VelocityStageParams<float>{{200.0f, 4.0f, 1e-3f}, -1.0f},
        VelocityStageParams<float>{{200.0f, 4.0f, std::nanf("")}, 3e4f}}) {
    VelocityStage<float> s{p};
    EXPECT_NE(s.status(), Status::ok);
    s.reset(2.0f, 1.0f);
    for (int k = 0; k < 50; ++k) {
      EXPECT_EQ(s.step(float(k)), 0.0f);
      EXPECT_EQ(s.step(1.0f, 2e-3f), 0.0f);
      EXPECT_EQ(s.derivative(), 0.0f);
    }
  }
}

TEST(VelocityStage, ResetSetsValueAndDerivative) {
  VelocityStage<double> s{{{200.0, 4.0, 1e-3}, 3e4}};
  s.reset(1.5, -0.25);
  EXPECT_EQ(s.value(), 1.5);
  EXPECT_NEAR(s.derivative(), -0.25, 1e-15);
  EXPECT_NEAR(s.qsmf_derivative(), -0.25, 1e-15);
  s.reset(2.0);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(s.step(2.0), 2.0);
  EXPECT_EQ(s.derivative(), 0.0);
}

// The range argument of velocity_stage.hpp: inputs at the limit, flipping, after a reset with
// the largest velocity: qsmf's x1 stays within twice the range, nothing becomes Inf or NaN.
TEST(VelocityStage, ExtremeInputsStayInRange) {
  const float m = VelocityStage<float>::max_sample;
  for (const float F : {1.0f, 200.0f, 1e30f}) {
    VelocityStage<float> s{{{F, 4.0f, 1e-3f}, 0.999e9f}};
    ASSERT_EQ(s.status(), Status::ok) << F;
    s.reset(m, std::numeric_limits<float>::max());
    for (int k = 0; k < 100000; ++k) {
      const float u = (k / 7) % 2 ? -m : m;
      s.step(u);
      ASSERT_LE(std::fabs(s.value()), 2.0f * m) << F << " " << k;
      ASSERT_TRUE(std::isfinite(s.derivative())) << k;
    }
  }
}

// What the stage is for: on a noisy sine with impulses, at an F that lets x1 follow the sine
// closely, its velocity is closer to the truth than qsmf's own x2 (which steps by F T), and than
// x2 at a smaller F that smooths it (the Kalman filter smooths what qsmf passes).
TEST(VelocityStage, ItsVelocityBeatsQsmfsX2OnNoisyImpulsiveData) {
  const std::vector<double> u = noisy_ramp<double>(6000, 4);
  VelocityStage<double> s{{{500.0, 4.0, 1e-3}, 3e4}};
  qsmf::Filter<double> smooth{{120.0, 4.0, 1e-3}};
  double e_stage = 0, e_qsmf = 0, e_smooth = 0;
  for (size_t k = 0; k < u.size(); ++k) {
    s.step(u[k]);
    smooth.step(u[k]);
    const double truth = 0.5 * 2.0 * M_PI * 1.5 * std::cos(2.0 * M_PI * 1.5 * double(k) * 1e-3);
    if (k < 1000) continue;
    e_stage += std::pow(s.derivative() - truth, 2);
    e_qsmf += std::pow(s.qsmf_derivative() - truth, 2);
    e_smooth += std::pow(smooth.derivative() - truth, 2);
  }
  std::printf("velocity RMSE: stage %.4g, qsmf x2 %.4g, qsmf x2 at F = 120 %.4g\n",
              std::sqrt(e_stage / 5000), std::sqrt(e_qsmf / 5000), std::sqrt(e_smooth / 5000));
  EXPECT_LT(e_stage, 0.5 * e_qsmf);
  EXPECT_LT(e_stage, e_smooth);
}

}  // namespace
