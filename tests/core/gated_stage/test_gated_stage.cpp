// GatedStage<R>: against make_golden.py's reference (qsmf as the paper's (21) is written, the
// Kalman filter in matrix form with the DARE's gain, gated by |u - x1|), its refusals, its range
// guard and its parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "qsmf/gated_stage.hpp"

namespace {

using qsmf::GatedStage;
using qsmf::GatedStageParams;
using qsmf::Status;

static_assert(std::is_trivially_copyable_v<GatedStage<float>>);
constexpr GatedStage<float> kConstexpr{{{200.0f, 4.0f, 1e-3f}, 3e4f, 0.1f}};
static_assert(kConstexpr.status() == Status::ok);

struct Case {
  double F = 0, alpha = 0, T = 0, ratio = 0, gate = 0;
  std::vector<double> u, x1, v;
  std::vector<int> accepted;
};

Case load(int i) {
  const std::string path =
      std::string(QSMF_GATED_GOLDEN_DIR) + "/gated_stage_" + std::to_string(i) + ".txt";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (run make_golden.py)");
  Case c;
  std::string line;
  bool params = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    if (!params) {
      ss >> c.F >> c.alpha >> c.T >> c.ratio >> c.gate;
      params = true;
      continue;
    }
    double u, x1, v;
    int a;
    ss >> u >> x1 >> v >> a;
    c.u.push_back(u);
    c.x1.push_back(x1);
    c.v.push_back(v);
    c.accepted.push_back(a);
  }
  return c;
}

// Double against the reference: x1 and the velocity to rounding (the two compute (21) and the
// update in different orders), every gate decision the same (the script keeps every sample
// 1e-6 away from the gate's edge), the coasted samples counted.
TEST(GatedStage, MatchesReference) {
  for (int i = 0; i < 5; ++i) {
    const Case c = load(i);
    ASSERT_EQ(c.u.size(), 2000u);
    GatedStage<double> s{{{c.F, c.alpha, c.T}, c.ratio, c.gate}};
    ASSERT_EQ(s.status(), Status::ok);
    s.reset(c.u[0]);
    uint32_t coasted = 0;
    double vmax = 0;
    for (double v : c.v) vmax = std::fmax(vmax, std::fabs(v));
    for (size_t k = 1; k < c.u.size(); ++k) {
      const double y = s.step(c.u[k]);
      coasted += c.accepted[k] ? 0u : 1u;
      ASSERT_NEAR(y, c.x1[k], 1e-9) << "case " << i << " sample " << k;
      ASSERT_NEAR(s.value(), c.x1[k], 1e-9);
      ASSERT_NEAR(s.derivative(), c.v[k], 1e-9 * vmax) << "case " << i << " sample " << k;
    }
    EXPECT_EQ(s.coasted(), coasted) << i;
    EXPECT_EQ(s.rejected(), 0u);
    EXPECT_EQ(s.saturated(), 0u);
  }
}

// Float follows the same reference to float's rounding on the case whose gate takes everything
// (no decision to flip).
TEST(GatedStage, FloatFollowsReference) {
  const Case c = load(4);
  GatedStage<float> s{{{float(c.F), float(c.alpha), float(c.T)}, float(c.ratio), float(c.gate)}};
  s.reset(float(c.u[0]));
  for (size_t k = 1; k < c.u.size(); ++k) {
    s.step(float(c.u[k]));
    ASSERT_NEAR(s.value(), c.x1[k], 1e-4) << k;
    ASSERT_NEAR(s.derivative(), c.v[k], 0.05) << k;
  }
}

// NaN, +-Inf and samples beyond KalmanCV's range are refused and counted; every state holds.
TEST(GatedStage, RefusesBadSamplesAndHolds) {
  GatedStage<double> s{{{200.0, 4.0, 1e-3}, 3e4, 0.1}};
  s.reset(0.5);
  for (int k = 0; k < 50; ++k) s.step(0.5 + 0.001 * k);
  const double x1 = s.value(), v = s.derivative(), xk = s.kalman_value();
  const double bad[] = {
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), 2 * GatedStage<double>::max_sample};
  for (double u : bad) EXPECT_EQ(s.step(u), x1);
  EXPECT_EQ(s.rejected(), 4u);
  EXPECT_EQ(s.value(), x1);
  EXPECT_EQ(s.derivative(), v);
  EXPECT_EQ(s.kalman_value(), xk);
  s.reset(std::numeric_limits<double>::quiet_NaN());  // refused and counted, state held
  EXPECT_EQ(s.rejected(), 5u);
  EXPECT_EQ(s.value(), x1);
}

// A gate that opens once in every n samples makes update-then-coast cycles whose product grows
// (a coast is x += v, v fixed): the guard keeps the state within max_state, counted, finite.
TEST(GatedStage, RangeGuardHoldsAnAdversarialInput) {
  const double T = 1e-3;
  GatedStage<double> s{{{1e-3, 1.0, T}, 1e6, 0.5}};  // qsmf nearly still: x1 stays near 0
  s.reset(0.0);
  const double big = 0.9 * GatedStage<double>::max_sample;
  for (int k = 0; k < 20000; ++k) {
    s.step(k % 7 == 0 ? 0.25 : (k % 2 ? big : -big));  // only the 0.25 samples are in the gate
    ASSERT_TRUE(std::isfinite(s.derivative())) << k;
    ASSERT_LE(std::fabs(s.kalman_value()), GatedStage<double>::max_state) << k;
  }
  EXPECT_GT(s.saturated(), 0u);
  EXPECT_GT(s.coasted(), 0u);
}

TEST(GatedStage, ParametersAreChecked) {
  using P = GatedStageParams<double>;
  EXPECT_EQ(GatedStage<double>::check(P{{200.0, 4.0, 1e-3}, 3e4, 0.1}), Status::ok);
  EXPECT_EQ(GatedStage<double>::check(P{{200.0, 4.0, 1e-3}, 3e4, 0.0}), Status::bad_param);
  EXPECT_EQ(GatedStage<double>::check(P{{200.0, 4.0, 1e-3}, 3e4, -1.0}), Status::bad_param);
  EXPECT_EQ(GatedStage<double>::check(P{{200.0, 4.0, 1e-3}, 3e4, std::nan("")}), Status::bad_param);
  EXPECT_EQ(GatedStage<double>::check(
                P{{200.0, 4.0, 1e-3}, 3e4, std::numeric_limits<double>::infinity()}),
            Status::ok);
  EXPECT_EQ(GatedStage<double>::check(P{{200.0, 0.5, 1e-3}, 3e4, 0.1}), Status::bad_alpha);
  EXPECT_EQ(GatedStage<double>::check(P{{200.0, 4.0, 1e-3}, -1.0, 0.1}), Status::bad_param);
  // An inert stage stays at 0 and counts only what a working one refuses too.
  GatedStage<double> s{P{{200.0, 4.0, 1e-3}, 3e4, 0.0}};
  EXPECT_EQ(s.status(), Status::bad_param);
  EXPECT_EQ(s.step(1.0), 0.0);
  EXPECT_EQ(s.derivative(), 0.0);
  EXPECT_EQ(s.rejected(), 0u);
  s.step(std::nan(""));
  EXPECT_EQ(s.rejected(), 1u);
}

}  // namespace
