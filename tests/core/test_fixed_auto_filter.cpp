// FixedAutoFilter<q16_16, K> against the double AutoFilter and a truth-seeing grid of fixed
// double filters on the same input (a sine under Gaussian noise, as test_auto_filter.cpp), and
// against FixedFilter itself where it cannot switch. The tolerance: the integer version rounds
// its memory to a power of two periods, starts its means at their first value and divides a
// window's sum by its nominal count (fixed_auto_filter.hpp), so its switches need not be the
// double one's; what must hold is the same quality: within 1.15 of the best fixed F, as the
// double one is asked, and within 10 % of the double one's RMSE (both are judged over 20 s,
// where two near-equal rungs of the ladder differ by a few per cent).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "impulse_bursts.hpp"
#include "qsmf/auto_filter.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/fixed_auto_filter.hpp"
#include "qsmf/fixed_filter.hpp"

namespace {

constexpr double kT = 0.001;
using Q = qsmf::q16_16;

struct Recording {
  std::vector<double> truth, u;
};

Recording sine(size_t n, double sigma, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Recording r;
  for (size_t k = 0; k < n; ++k) {
    r.truth.push_back(10.0 * std::sin(2.0 * M_PI * 0.5 * kT * double(k)));
    r.u.push_back(r.truth.back() + sigma * g(rng));
  }
  return r;
}

double rmse(const std::vector<double>& y, const std::vector<double>& truth, size_t from) {
  double s = 0;
  for (size_t k = from; k < y.size(); ++k) s += (y[k] - truth[k]) * (y[k] - truth[k]);
  return std::sqrt(s / double(y.size() - from));
}

double best_fixed_rmse(const Recording& r, size_t from, double* best_F) {
  double best = std::numeric_limits<double>::infinity();
  for (double e = 0.0; e <= 7.0; e += 1.0 / 12.0) {
    const double F = std::pow(10.0, e);
    qsmf::Filter<double> f{{F, 4.0, kT}};
    f.reset(r.u[0]);
    std::vector<double> y(r.u.size());
    for (size_t k = 0; k < r.u.size(); ++k) y[k] = f.step(r.u[k]);
    const double e2 = rmse(y, r.truth, from);
    if (e2 < best) {
      best = e2;
      *best_F = F;
    }
  }
  return best;
}

qsmf::AutoParams<double> params(double F0) {
  // q16_16 holds c = F T^2 from 16 LSB of its scale 2^-28 (F = 0.06 at 1 kHz) to (alpha + 1) c
  // below 4 units (F = 8e5 at alpha = 4): around the best F of these recordings (about 4e4),
  // from 16 times above to 64 times below (the float test's 100 times above is beyond it).
  qsmf::AutoParams<double> p{{F0, 4.0, kT}, 300.0, 7e5};
  p.memory_s = 4.0;
  p.search = qsmf::AutoSearch::ladder;  // the double one's too: the fixed-point one has no hill
  return p;
}

// Both filters started at the first sample and run over r: their RMSEs from `from` on.
struct Both {
  double fixed, dbl;
};
template <size_t K> Both run_both(qsmf::FixedAutoFilter<Q, K>& fx, qsmf::AutoFilter<double, K>& fl,
                                  const Recording& r, size_t from) {
  fx.reset(Q::from_double(r.u[0]));
  fl.reset(r.u[0]);
  std::vector<double> yx(r.u.size()), yf(r.u.size());
  for (size_t k = 0; k < r.u.size(); ++k) {
    yx[k] = fx.step(Q::from_double(r.u[k])).to_double();
    yf[k] = fl.step(r.u[k]);
  }
  return {rmse(yx, r.truth, from), rmse(yf, r.truth, from)};
}

template <size_t K> void against_double(double ratio) {
  const size_t n = 60000, from = 40000;
  for (uint32_t seed : {1u, 2u}) {
    const Recording r = sine(n, 0.2, seed);
    double best_F = 0;
    const double best = best_fixed_rmse(r, from, &best_F);
    for (double start : {best_F * 16.0, best_F / 64.0}) {
      qsmf::AutoParams<double> p = params(start);
      p.ratio = ratio;
      qsmf::FixedAutoFilter<Q, K> fx{p};
      qsmf::AutoFilter<double, K> fl{p};
      ASSERT_EQ(fx.status(), qsmf::Status::ok);
      ASSERT_EQ(fl.status(), qsmf::Status::ok);
      const auto [ex, ef] = run_both(fx, fl, r, from);
      std::printf(
          "K %zu seed %u start %.4g: fixed F %.4g (%u switches) RMSE %.4g, double F %.4g (%u "
          "switches) RMSE %.4g, best fixed %.4g: %.4g; fixed/double %.3f, fixed/best %.3f\n",
          K, seed, start, fx.params().F, fx.switches(), ex, fl.params().F, fl.switches(), ef,
          best_F, best, ex / ef, ex / best);
      EXPECT_LT(ex / best, 1.15) << "start " << start;
      EXPECT_LT(std::fabs(std::log(ex / ef)), std::log(1.10)) << "start " << start;
      EXPECT_LT(std::fabs(std::log(fx.params().F / best_F)), std::log(3.0)) << "start " << start;
      EXPECT_GE(fx.switches(), 2u);
    }
  }
}

TEST(FixedAutoFilter, MatchesTheDoubleAutoFilterFromFarAboveAndBelow) { against_double<4>(4.0); }
TEST(FixedAutoFilter, EightCandidatesMatchTheDoubleAutoFilter) { against_double<8>(2.0); }

// Dense impulse bursts (as test_auto_filter.cpp's ImpulseBurstsDoNotDriveFUp: 3 % of the samples
// start one, 1-8 samples long, 50-200 noise sds): started near the top of what q16_16 holds here
// (6e5, about 90 times the best F), the integer filter must come down as the double one does, to
// within 2.5 of the best fixed filter (measured 1.04-1.37). Before it had the double one's impulse
// anchor it never switched (11.5-11.8 times the best).
TEST(FixedAutoFilter, ImpulseBurstsDoNotHoldFUp) {
  const size_t n = 30000, from = 20000;
  for (uint32_t seed : {1u, 2u}) {
    Recording r = sine(n, 0.05, seed);
    qsmf::test::add_bursts(r.u, seed);
    double best_F = 0;
    const double best = best_fixed_rmse(r, from, &best_F);
    qsmf::AutoParams<double> p = params(6e5);
    qsmf::FixedAutoFilter<Q, 8> fx{p};
    qsmf::AutoFilter<double, 8> fl{p};
    ASSERT_EQ(fx.status(), qsmf::Status::ok);
    const auto [ex, ef] = run_both(fx, fl, r, from);
    std::printf(
        "bursts seed %u: fixed F %.4g (%u switches) RMSE %.4g, double F %.4g RMSE %.4g, best "
        "fixed %.4g: %.4g; fixed/best %.3f\n",
        seed, fx.params().F, fx.switches(), ex, fl.params().F, ef, best_F, best, ex / best);
    EXPECT_LT(ex / best, 2.5) << "seed " << seed;
    EXPECT_GE(fx.switches(), 1u);
  }
}

// With a grid of one level nothing can win, and the output is FixedFilter's, bit for bit.
TEST(FixedAutoFilter, WithoutAChoiceIsTheFixedFilter) {
  const Recording r = sine(20000, 0.2, 5);
  qsmf::AutoParams<double> p = params(4e4);
  p.F_min = p.F_max = 4e4;
  qsmf::FixedAutoFilter<Q, 4> a{p};
  ASSERT_EQ(a.status(), qsmf::Status::ok);
  EXPECT_EQ(a.levels(), 1u);
  qsmf::Filter<Q> f{qsmf::Params<double>{4e4, 4.0, kT}};
  a.reset(Q::from_double(r.u[0]));
  f.reset(Q::from_double(r.u[0]));
  for (size_t k = 0; k < r.u.size(); ++k) {
    const Q u = Q::from_double(r.u[k]);
    ASSERT_EQ(a.step(u).raw, f.step(u).raw) << "step " << k;
    ASSERT_EQ(a.derivative().raw, f.derivative().raw) << "step " << k;
  }
  EXPECT_EQ(a.switches(), 0u);
}

// A step moves x1 by v' with |v'| <= |v| + alpha c (raw, scale S), the F it ran with.
TEST(FixedAutoFilter, ASwitchDoesNotMakeTheOutputJump) {
  const Recording r = sine(30000, 0.2, 3);
  qsmf::FixedAutoFilter<Q, 4> a{params(300.0)};  // 128 times below the best F
  ASSERT_EQ(a.status(), qsmf::Status::ok);
  a.reset(Q::from_double(r.u[0]));
  uint32_t seen = 0;
  for (size_t k = 0; k < r.u.size(); ++k) {
    const int32_t x1 = a.value().raw, v2 = a.derivative().raw;  // x2 in raw units per second
    const double c = double(a.live_c()) / double(1 << 12);      // scale S = 28 -> raw
    const uint32_t before = a.switches();
    a.step(Q::from_double(r.u[k]));
    const double bound = std::fabs(double(v2) * kT) + 4.0 * c + 2.0;  // + roundings to raw
    EXPECT_LE(std::fabs(double(a.value().raw) - double(x1)), bound) << "step " << k;
    if (a.switches() != before) ++seen;
  }
  EXPECT_GE(seen, 3u);
}

TEST(FixedAutoFilter, FollowsTheSetupContract) {
  using A = qsmf::FixedAutoFilter<Q, 8>;
  constexpr qsmf::AutoParams<double> good{{4e4, 4.0, 0.001}, 300.0, 7e5};
  static_assert(A::check(good) == qsmf::Status::ok);
  qsmf::AutoParams<double> bad = good;
  bad.F_max = 1e9;  // (alpha + 1) c beyond q16_16's internal format
  EXPECT_EQ(A::check(bad), qsmf::Status::fixed_overflow);
  bad = good;
  bad.ratio = 16.0;  // levels 4x apart down to F_min: the lowest has c below 16 LSB
  bad.F_min = 0.01;
  EXPECT_EQ(A::check(bad), qsmf::Status::fixed_resolution);
  bad = good;
  bad.ratio = 1.01;  // far more than G = 32 levels
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_range);
  bad = good;
  bad.memory_s = 2000.0;  // memory_s / T beyond 2^20
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_param);
  bad = good;
  bad.search = qsmf::AutoSearch::hill;  // the float AutoFilter's only; automatic is the ladder here
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_param);
  bad = good;
  bad.objective = qsmf::AutoObjective::derivative;  // the float AutoFilter's only
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_param);
  bad = good;
  bad.start.alpha = 0.5;
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_alpha);
  A inert{bad};
  EXPECT_EQ(inert.status(), qsmf::Status::bad_alpha);
  inert.reset(Q::from_double(3.0));
  for (double u : {1.0, 2.0, 5.0}) EXPECT_EQ(inert.step(Q::from_double(u)).raw, 0);
  EXPECT_EQ(inert.derivative().raw, 0);
  EXPECT_EQ(inert.switches(), 0u);
  // 1 KiB before the impulse anchor (1008 B); it and its pending terms take 120 B more.
  static_assert(sizeof(qsmf::FixedAutoFilter<Q, 8>) <= 1152, "state within 1.125 KiB");
}

}  // namespace
