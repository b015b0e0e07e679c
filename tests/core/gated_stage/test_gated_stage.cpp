// GatedStage<R>: against make_golden.py's reference (qsmf as the paper's (21) is written, the
// Kalman filter in matrix form with the DARE's gain, gated by |u - x1|), its refusals, its range
// guard and its parameters; step(u, dt) against the same reference over a dt per sample, and its
// refusals of a bad dt.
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
  std::vector<double> u, dt, x1, v;
  std::vector<int> accepted;
};

// gated_stage_N.txt, or with_dt gated_stage_dt_N.txt (a dt column after u).
Case load(int i, bool with_dt = false) {
  const std::string path = std::string(QSMF_GATED_GOLDEN_DIR) +
                           (with_dt ? "/gated_stage_dt_" : "/gated_stage_") + std::to_string(i) +
                           ".txt";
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
    double u, dt = 0, x1, v;
    int a;
    ss >> u;
    if (with_dt) ss >> dt;
    ss >> x1 >> v >> a;
    c.u.push_back(u);
    c.dt.push_back(dt);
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

// step(u, dt) against the reference over a dt per sample: dt = T among others (step(u)'s path),
// lost frames (coasting through 20 T outside the gate), jittered time stamps.
TEST(GatedStage, MatchesReferenceOverDt) {
  for (int i = 0; i < 3; ++i) {
    const Case c = load(i, true);
    ASSERT_EQ(c.u.size(), 2000u);
    GatedStage<double> s{{{c.F, c.alpha, c.T}, c.ratio, c.gate}};
    s.reset(c.u[0]);
    uint32_t coasted = 0;
    size_t at_T = 0;
    double vmax = 0;
    for (double v : c.v) vmax = std::fmax(vmax, std::fabs(v));
    for (size_t k = 1; k < c.u.size(); ++k) {
      at_T += c.dt[k] == c.T ? 1u : 0u;
      const double y = s.step(c.u[k], c.dt[k]);
      coasted += c.accepted[k] ? 0u : 1u;
      ASSERT_NEAR(y, c.x1[k], 1e-9) << "case " << i << " sample " << k;
      ASSERT_NEAR(s.derivative(), c.v[k], 1e-9 * vmax) << "case " << i << " sample " << k;
    }
    EXPECT_EQ(s.coasted(), coasted) << i;
    EXPECT_GT(coasted, 0u) << i;  // the gate refused some: the coast over dt is exercised
    EXPECT_LT(at_T, c.u.size() - 1) << i;
    EXPECT_EQ(s.rejected(), 0u);
    EXPECT_EQ(s.saturated(), 0u);
  }
}

// The stage over dt written out here, in float, bit for bit: Filter's step over dt, then the
// alpha-beta tracker of kalman_cv.hpp over dt (prediction x + v dt/T, Kalata's gains of
// ratio dt^2) where |u - x1| <= gate, the prediction alone elsewhere.
TEST(GatedStage, OverDtIsQsmfOverDtThenTheGatedKalmanFilter) {
  const float T = 1e-3f, gate = 0.15f, ratio = 3e4f, inv_T = 1.0f / T;
  const Case c = load(0, true);
  GatedStage<float> s{{{200.0f, 4.0f, T}, ratio, gate}};
  qsmf::Filter<float> f{{200.0f, 4.0f, T}};
  float x = 0, v = 0;  // the Kalman filter's state, v per sample
  const qsmf::AlphaBeta<float> gT = qsmf::detail::kalata_gains(ratio * T * T);
  uint32_t coasted = 0;
  for (size_t i = 0; i < c.u.size(); ++i) {
    const float u = float(c.u[i]), dt = float(c.dt[i]) * (i % 7 == 3 ? 1.37f : 1.0f);
    const float y = f.step(u, dt);
    ASSERT_EQ(s.step(u, dt), y) << i;
    const bool at_T = dt == T;
    const float q = dt * inv_T;
    const float p = at_T ? x + v : x + v * q;
    if (std::fabs(u - y) <= gate) {
      const qsmf::AlphaBeta<float> g = at_T ? gT : qsmf::detail::kalata_gains(ratio * dt * dt);
      const float r = u - p;
      x = p + g.alpha * r;
      v = at_T ? v + g.beta * r : v + g.beta * r / q;
    } else {
      x = p;
      ++coasted;
    }
    ASSERT_EQ(s.kalman_value(), x) << i;
    ASSERT_EQ(s.derivative(), v * inv_T) << i;
  }
  EXPECT_EQ(s.coasted(), coasted);
  EXPECT_GT(coasted, 0u);
}

TEST(GatedStage, StepOverTheOwnPeriodIsStep) {
  const Case c = load(0);
  GatedStage<float> a{{{200.0f, 4.0f, 1e-3f}, 3e4f, 0.15f}}, b = a;
  for (const double u : c.u) {
    ASSERT_EQ(a.step(float(u)), b.step(float(u), 1e-3f));
    ASSERT_EQ(a.derivative(), b.derivative());
    ASSERT_EQ(a.kalman_value(), b.kalman_value());
  }
  EXPECT_EQ(a.coasted(), b.coasted());
  EXPECT_GT(a.coasted(), 0u);
}

// A bad dt (qsmf's rule: not finite, not > 0; the Kalman filter's: beyond 2^16 T or below
// T/2^16) and a bad sample over a good dt are refused and counted, every state held: the stage
// stepped with them interleaved stays bit for bit the one stepped without.
TEST(GatedStage, RefusesBadPeriodsAndHolds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double big = GatedStage<double>::max_sample * 1.0000001;
  const Case c = load(0);
  GatedStage<double> clean{{{200.0, 4.0, 1e-3}, 3e4, 0.15}}, dirty = clean;
  uint32_t refused = 0;
  for (size_t i = 0; i < c.u.size(); ++i) {
    if (i % 41 == 7) {
      const double held = dirty.value(), d = dirty.derivative(), xk = dirty.kalman_value();
      const uint32_t coasted = dirty.coasted();
      for (const double bad : {nan, inf, -inf, big, -big}) {
        EXPECT_EQ(dirty.step(bad, 2e-3), held);
        ++refused;
      }
      for (const double dt : {0.0, -1e-3, nan, inf, -inf, 1e-3 * 65537.0, 1e-3 / 65537.0}) {
        EXPECT_EQ(dirty.step(c.u[i], dt), held) << dt;
        ++refused;
      }
      EXPECT_EQ(dirty.value(), held);
      EXPECT_EQ(dirty.derivative(), d);
      EXPECT_EQ(dirty.kalman_value(), xk);
      EXPECT_EQ(dirty.coasted(), coasted);
      EXPECT_EQ(dirty.rejected(), refused);
    }
    const double dt = i % 3 == 1 ? 2e-3 : 1e-3;
    ASSERT_EQ(dirty.step(c.u[i], dt), clean.step(c.u[i], dt)) << i;
    ASSERT_EQ(dirty.derivative(), clean.derivative());
  }
  EXPECT_EQ(dirty.rejected(), refused);
  EXPECT_EQ(clean.rejected(), 0u);
  // The extremes of the Kalman filter's range are taken.
  EXPECT_EQ(dirty.step(0.1, 1e-3 * 65536.0) == dirty.value(), true);
  EXPECT_EQ(dirty.rejected(), refused);
  dirty.step(0.1, 1e-3 / 65536.0);
  EXPECT_EQ(dirty.rejected(), refused);
  // An inert stage counts a bad sample but not a bad dt (every sample fails its bound first).
  GatedStage<double> inert{{{200.0, 4.0, 1e-3}, 3e4, 0.0}};
  inert.step(0.5, nan);
  EXPECT_EQ(inert.rejected(), 0u);
  inert.step(nan, 1e-3);
  EXPECT_EQ(inert.rejected(), 1u);
}

// The adversarial input of RangeGuardHoldsAnAdversarialInput over the shortest and longest dts
// stays finite and within max_state; and the longest dt (2^16 T) from the largest state: the
// prediction x + v dt/T passes max, and the guard clamps it (counted) before anything reaches Inf.
TEST(GatedStage, RangeGuardHoldsOverTheLongestDt) {
  const double T = 1e-3, big = 0.9 * GatedStage<double>::max_sample;
  GatedStage<double> s{{{1e-3, 1.0, T}, 1e6, 0.5}};
  s.reset(0.0);
  for (int k = 0; k < 20000; ++k) {
    const double dt = k % 5 == 0 ? T * 65536.0 : (k % 5 == 1 ? T / 65536.0 : T);
    s.step(k % 7 == 0 ? 0.25 : (k % 2 ? big : -big), dt);
    ASSERT_TRUE(std::isfinite(s.derivative())) << k;
    ASSERT_TRUE(std::isfinite(s.kalman_value())) << k;
    ASSERT_LE(std::fabs(s.kalman_value()), GatedStage<double>::max_state) << k;
    ASSERT_LE(std::fabs(s.derivative() * T), GatedStage<double>::max_state) << k;
  }
  // From the edge of the range, a coast over 2^16 T: x + v 2^16 is above max.
  GatedStage<double> e{{{1e-3, 1.0, T}, 1e6, 1e-300}};
  e.reset(0.0, GatedStage<double>::max_state / T);
  const uint32_t sat = e.saturated();
  e.step(1.0, T * 65536.0);
  EXPECT_TRUE(std::isfinite(e.kalman_value()));
  EXPECT_EQ(e.kalman_value(), GatedStage<double>::max_state);
  EXPECT_EQ(e.saturated(), sat + 1);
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
