// AutoFilter against the truth it never sees, with a truth-seeing grid of fixed filters as the
// reference: on a sine under Gaussian noise, started 100 times too high and too low in F, it must
// reach the grid's best F and filter about as well as that best fixed filter; in each regime of a
// recording whose noise or speed changes half-way it must come within 15 % of that regime's own
// best fixed filter (and beat the best single fixed tuning of the whole recording where the best
// F moves); a switch must not make the output jump; bad samples are refused and counted; the
// setup contract holds (qsmf/status.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "impulse_bursts.hpp"
#include "qsmf/auto_filter.hpp"
#include "qsmf/filter.hpp"

namespace {

constexpr double kT = 0.001;

struct Recording {
  std::vector<double> truth, u;
};

// A sine of amplitude 10 and frequency hz under white Gaussian noise of sd sigma; from sample
// `change` on (when change != 0) the noise is sigma2 and the frequency hz2, the phase continuing.
Recording sine(size_t n, double sigma, uint32_t seed, size_t change = 0, double sigma2 = 0,
               double hz = 0.5, double hz2 = 0.5) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Recording r;
  double phase = 0;
  for (size_t k = 0; k < n; ++k) {
    const bool after = change != 0 && k >= change;
    r.truth.push_back(10.0 * std::sin(phase));
    r.u.push_back(r.truth.back() + (after ? sigma2 : sigma) * g(rng));
    phase += 2.0 * M_PI * (after ? hz2 : hz) * kT;
  }
  return r;
}

double rmse(const std::vector<double>& y, const std::vector<double>& truth, size_t from,
            size_t to) {
  double s = 0;
  for (size_t k = from; k < to; ++k) s += (y[k] - truth[k]) * (y[k] - truth[k]);
  return std::sqrt(s / double(to - from));
}

// The reference: fixed filters on a log grid of F (12 per decade), started at the first sample
// as qsmf-filter starts them; the best RMSE over [from, to) and its F.
struct Best {
  double F, rmse;
};
Best best_fixed(const Recording& r, double alpha, size_t from, size_t to) {
  Best b{0, std::numeric_limits<double>::infinity()};
  for (double e = 0.0; e <= 7.0; e += 1.0 / 12.0) {
    const double F = std::pow(10.0, e);
    qsmf::Filter<double> f{{F, alpha, kT}};
    f.reset(r.u[0]);
    std::vector<double> y(r.u.size());
    for (size_t k = 0; k < r.u.size(); ++k) y[k] = f.step(r.u[k]);
    const double e2 = rmse(y, r.truth, from, to);
    if (e2 < b.rmse) b = {F, e2};
  }
  return b;
}

// The ladder's (AutoFilter.*): the hill's tests (AutoFilterHill.*) set search = hill.
qsmf::AutoParams<double> auto_params(double F0) {
  qsmf::AutoParams<double> p{{F0, 4.0, kT}, 1.0, 1e7};
  p.memory_s = 4.0;
  p.search = qsmf::AutoSearch::ladder;
  return p;
}

// The filter started at the first sample and stepped over u; with F_at, the live F after
// sample `at` too (the end of a recording's first regime).
template <size_t K> std::vector<double> run(qsmf::AutoFilter<double, K>& a,
                                            const std::vector<double>& u, size_t at = 0,
                                            double* F_at = nullptr) {
  std::vector<double> y(u.size());
  a.reset(u[0]);
  for (size_t k = 0; k < u.size(); ++k) {
    y[k] = a.step(u[k]);
    if (F_at != nullptr && k == at) *F_at = a.params().F;
  }
  return y;
}

// K = 4 on a ladder of ratio 4 (rungs F/8 .. 8F) and K = 8 on a ladder of ratio 2 (F/11 .. 11F);
// the hill search from a step of `ratio`, its two lanes reported on either side of the live F.
template <size_t K>
void reaches_the_best(double ratio, qsmf::AutoSearch search = qsmf::AutoSearch::ladder) {
  const bool hill = search == qsmf::AutoSearch::hill;
  const size_t n = 60000;  // 60 s; judged over the last 20
  for (uint32_t seed : {1u, 2u}) {
    const Recording r = sine(n, 0.2, seed);
    const Best b = best_fixed(r, 4.0, 40000, n);
    for (double start : {b.F * 100.0, b.F / 100.0}) {
      qsmf::AutoParams<double> p = auto_params(start);
      p.ratio = ratio;
      p.search = search;
      qsmf::AutoFilter<double, K> a{p};
      ASSERT_EQ(a.status(), qsmf::Status::ok);
      const std::vector<double> y = run(a, r.u);
      const double got = rmse(y, r.truth, 40000, n);
      std::printf(
          "%s K %zu seed %u start F %.4g: live F %.4g (best fixed %.4g), RMSE %.4g / %.4g = "
          "%.3f, %u switches\n",
          hill ? "hill" : "ladder", K, seed, start, a.params().F, b.F, got, b.rmse, got / b.rmse,
          a.switches());
      EXPECT_LT(std::fabs(std::log(a.params().F / b.F)), std::log(3.0)) << "start " << start;
      EXPECT_LT(got / b.rmse, 1.15) << "start " << start;
      // 100 times off is more than one switch away: the outer rungs are 8 and 11 times off, the
      // hill's first step 4.
      EXPECT_GE(a.switches(), 2u);
      if (hill) {  // the lanes lie on either side of the live F; there are two
        EXPECT_LT(a.candidate_F(0), a.params().F);
        EXPECT_GT(a.candidate_F(1), a.params().F);
        EXPECT_EQ(a.candidate_F(2), 0.0);
      }
    }
  }
}

TEST(AutoFilter, ReachesTheBestFixedTuningFromFarAboveAndBelow) { reaches_the_best<4>(4.0); }
TEST(AutoFilter, EightCandidatesReachTheBestFixedTuningFromFarAboveAndBelow) {
  reaches_the_best<8>(2.0);
}

// For a sine the best F is set by its acceleration more than by the noise: ten times the noise
// moves it little, and a self-tuning filter must not wander off it either.
TEST(AutoFilter, StaysAtTheBestWhenTheNoiseGrows) {
  const size_t n = 80000;
  const Recording r = sine(n, 0.05, 7, 40000, 0.5);  // ten times the noise from 40 s on
  // Each regime's own best fixed tuning (fed that regime's noise from the start).
  const Best quiet = best_fixed(sine(40000, 0.05, 7), 4.0, 20000, 40000);
  const Best noisy = best_fixed(sine(n, 0.5, 7), 4.0, 60000, n);
  qsmf::AutoFilter<double, 4> a{auto_params(quiet.F)};
  double F_quiet = 0;
  const std::vector<double> y = run(a, r.u, 39999, &F_quiet);
  const double got = rmse(y, r.truth, 60000, n);
  std::printf(
      "quiet: F %.4g (its best %.4g); noisy: F %.4g (its best %.4g), RMSE %.4g / %.4g = "
      "%.3f\n",
      F_quiet, quiet.F, a.params().F, noisy.F, got, noisy.rmse, got / noisy.rmse);
  EXPECT_LT(std::fabs(std::log(a.params().F / noisy.F)), std::log(3.0));
  EXPECT_LT(got / noisy.rmse, 1.15);
}

// The acceleration bound a sine needs grows with the square of its frequency: 0.2 Hz then 2 Hz
// moves the best F about a hundredfold, which a fixed tuning cannot serve both sides of.
TEST(AutoFilter, FollowsTheSignalWhenItSpeedsUp) {
  const size_t n = 80000;
  const Recording r = sine(n, 0.2, 11, 40000, 0.2, 0.2, 2.0);
  const Best slow = best_fixed(sine(40000, 0.2, 11, 0, 0, 0.2, 0.2), 4.0, 20000, 40000);
  const Best fast = best_fixed(sine(n, 0.2, 11, 0, 0, 2.0, 2.0), 4.0, 60000, n);
  const Best whole = best_fixed(r, 4.0, 20000, n);  // the best single tuning for both
  qsmf::AutoFilter<double, 4> a{auto_params(slow.F)};
  double F_slow = 0;
  const std::vector<double> y = run(a, r.u, 39999, &F_slow);
  const double slow_ratio = rmse(y, r.truth, 20000, 40000) / slow.rmse;
  const double fast_ratio = rmse(y, r.truth, 60000, n) / fast.rmse;
  qsmf::Filter<double> single{{whole.F, 4.0, kT}};
  single.reset(r.u[0]);
  std::vector<double> ys(n);
  for (size_t k = 0; k < n; ++k) ys[k] = single.step(r.u[k]);
  const double single_worst = std::max(rmse(ys, r.truth, 20000, 40000) / slow.rmse,
                                       rmse(ys, r.truth, 60000, n) / fast.rmse);
  std::printf(
      "slow: F %.4g (its best %.4g) ratio %.3f; fast: F %.4g (its best %.4g) ratio %.3f; "
      "best single fixed F %.4g, worst regime ratio %.3f\n",
      F_slow, slow.F, slow_ratio, a.params().F, fast.F, fast_ratio, whole.F, single_worst);
  EXPECT_LT(std::max(slow_ratio, fast_ratio), 1.15);
  EXPECT_LT(std::max(slow_ratio, fast_ratio), single_worst);
}

// Every step of (21) moves x1 by v' with |v'| <= |v| + alpha c (the outer gsat of (21b)); a
// bumpless switch keeps that bound with the new c, where a restart at rest or at u would not.
// Dense impulse bursts (3 % of the samples start one, 1-8 samples long, 50-200 noise sds) and
// false echoes (bursts of one plausible wrong value): a filter whose F follows them has an error
// of the impulses' size, and the scores must see that, though a high F's prediction sits on a
// burst after its first sample (the mask judges by an anchor that coasts through flagged
// samples, and scores them against it). Started where the front ends start, 7/8 of the way up
// a range of 10^7, which follows everything, it must come down to within 2.5 of the best fixed
// filter (a truth-seeing grid; measured 1.06-1.89); before the anchor it went to the top of the
// range (F_max, 13-14 times the best on all four).
Recording with_bursts(size_t n, uint32_t seed, bool echo) {
  Recording r = sine(n, 0.05, seed);
  qsmf::test::add_bursts(r.u, seed, echo);
  return r;
}

// AutoFilter<double, 8> started as the front ends start it, on bursts and on false echoes (seeds
// 1-2, 30 s, judged over the last 10): its RMSE over the best fixed F's, its live F (the median
// over those 10 s: a lag-guard raise in the last second is not where F stays) and that best F.
struct BurstRun {
  std::string what;  // "bursts seed 1", ...
  double ratio, F, best_F;
};
std::vector<BurstRun> burst_runs(qsmf::AutoSearch search) {
  const size_t n = 30000;
  std::vector<BurstRun> runs;
  for (const bool echo : {false, true}) {
    for (uint32_t seed : {1u, 2u}) {
      const Recording r = with_bursts(n, seed, echo);
      const Best b = best_fixed(r, 4.0, 20000, n);
      qsmf::AutoParams<double> p = auto_params(qsmf::auto_start_F(1.0, 1e7));
      p.search = search;
      qsmf::AutoFilter<double, 8> a{p};
      std::vector<double> y(n), F;
      a.reset(r.u[0]);
      for (size_t k = 0; k < n; ++k) {
        y[k] = a.step(r.u[k]);
        if (k >= 20000) F.push_back(a.params().F);
      }
      const auto mid = F.begin() + std::ptrdiff_t(F.size() / 2);
      std::nth_element(F.begin(), mid, F.end());
      const double got = rmse(y, r.truth, 20000, n);
      runs.push_back(
          {std::string(echo ? "false echoes" : "bursts") + " seed " + std::to_string(seed),
           got / b.rmse, *mid, b.F});
      std::printf(
          "%s %s: live F %.4g at the end, %.4g the median (best fixed %.4g), RMSE %.4g / %.4g = "
          "%.3f, %u switches\n",
          search == qsmf::AutoSearch::hill ? "hill" : "ladder", runs.back().what.c_str(),
          a.params().F, runs.back().F, b.F, got, b.rmse, got / b.rmse, a.switches());
    }
  }
  return runs;
}

TEST(AutoFilter, ImpulseBurstsDoNotDriveFUp) {
  for (const BurstRun& r : burst_runs(qsmf::AutoSearch::ladder)) {
    EXPECT_LT(r.ratio, 2.5) << r.what;
    EXPECT_LT(r.F, 30.0 * r.best_F) << r.what;
  }
}

// adapt_alpha: two more rungs, the live F scaled with alpha at half and twice the live alpha
// (within [1, 8]). From 100 times too high in F at alpha 4, it must reach within 1.15 of the best
// fixed (F, alpha) over alpha 1, 2, 4, 8 (a truth-seeing grid; measured 1.05-1.07), as the
// fixed-alpha filter reaches its alpha's best; the live alpha stays one of 1, 2, 4, 8.
TEST(AutoFilter, AdaptAlphaReachesTheBestTuning) {
  const size_t n = 60000;
  for (uint32_t seed : {1u, 2u}) {
    const Recording r = sine(n, 0.2, seed);
    Best best{0, std::numeric_limits<double>::infinity()};
    double best_alpha = 0;
    for (double alpha : {1.0, 2.0, 4.0, 8.0}) {
      const Best b = best_fixed(r, alpha, 40000, n);
      if (b.rmse < best.rmse) {
        best = b;
        best_alpha = alpha;
      }
    }
    qsmf::AutoParams<double> p = auto_params(best.F * 100.0);
    p.adapt_alpha = true;
    qsmf::AutoFilter<double, 8> a{p};
    ASSERT_EQ(a.status(), qsmf::Status::ok);
    const std::vector<double> y = run(a, r.u);
    const double got = rmse(y, r.truth, 40000, n);
    const double alpha = a.params().alpha;
    std::printf("seed %u: live F %.4g alpha %g (best %.4g alpha %g), RMSE %.4g / %.4g = %.3f\n",
                seed, a.params().F, alpha, best.F, best_alpha, got, best.rmse, got / best.rmse);
    EXPECT_LT(got / best.rmse, 1.15);
    EXPECT_TRUE(alpha == 1.0 || alpha == 2.0 || alpha == 4.0 || alpha == 8.0) << alpha;
    // The best alpha here is 1 (measured: live 1 and 2): it moved from 4 toward it.
    EXPECT_LT(alpha, 4.0);
  }
  // Its alphas reach 8: the range must hold there, and the start alpha must be one it can take.
  qsmf::AutoParams<double> p = auto_params(100.0);
  p.adapt_alpha = true;
  p.start.alpha = 10.0;
  EXPECT_EQ(qsmf::check(p), qsmf::Status::bad_alpha);
}

// Started at 1e7, 250 times the best F: several switches, none of which moves the output by more
// than a step of (21) at the F it ran with may.
void switches_bumplessly(qsmf::AutoSearch search) {
  const Recording r = sine(30000, 0.2, 3);
  qsmf::AutoParams<double> p = auto_params(1e7);
  p.search = search;
  qsmf::AutoFilter<double, 4> a{p};
  ASSERT_EQ(a.status(), qsmf::Status::ok);
  a.reset(r.u[0]);
  uint32_t seen = 0;
  for (size_t k = 0; k < r.u.size(); ++k) {
    // The F this step runs with: a switch takes effect after a step, for the next one.
    const double x1 = a.value(), v = a.derivative() * kT, c = a.params().F * kT * kT;
    const uint32_t before = a.switches();
    a.step(r.u[k]);
    const double bound = std::fabs(v) + 4.0 * c;
    EXPECT_LE(std::fabs(a.value() - x1), bound * (1 + 1e-12)) << "step " << k;
    if (a.switches() != before) ++seen;
  }
  EXPECT_GE(seen, 3u);
}

TEST(AutoFilter, ASwitchDoesNotMakeTheOutputJump) { switches_bumplessly(qsmf::AutoSearch::ladder); }

// search = hill: two lanes beside the live F (F / s and F x s) that climb towards the better side.
// From 100 times too high and too low it must reach within 1.15 of the best fixed F's RMSE (a
// truth-seeing grid) and within 3 times that F, as the ladder does; every switch bumpless; the
// lanes it reports around the live F; and a hill with what it cannot do (the objective
// derivative, adapt_alpha) refused.
TEST(AutoFilterHill, ReachesTheBestFixedTuningFromFarAboveAndBelow) {
  reaches_the_best<4>(4.0, qsmf::AutoSearch::hill);
}

TEST(AutoFilterHill, ASwitchDoesNotMakeTheOutputJump) {
  switches_bumplessly(qsmf::AutoSearch::hill);
}

TEST(AutoFilterHill, ImpulseBurstsDoNotDriveFUp) {
  for (const BurstRun& r : burst_runs(qsmf::AutoSearch::hill)) {
    // Measured 1.00-1.02 (the ladder 1.06-1.89; 1.00-1.21 before suspects lasted 32 scored
    // samples, 1.60-1.94 before the lag guard ignored the way back after an impulse).
    EXPECT_LT(r.ratio, 1.4) << r.what;
    EXPECT_LT(std::fabs(std::log(r.F / r.best_F)), std::log(3.0)) << r.what;
  }
}

// Contaminated Gaussian noise (heavy-tailed in sim/tune/validate: 8 % of the samples carry a
// single-sample impulse of up to 15 sds, half of them small enough to pass the mask as readings)
// on a sine: above the best F the error curve is flat for decades, where the filter passes the
// noise, and a fine pair of lanes sees no slope there. Started 100 times too high, on that flat
// top, it must come down to within 1.5 of the best fixed RMSE over the last 20 s of 60 (measured
// 1.00-1.38); without the wide probe three of the four seeds stayed 1.7-1.8 (F up to 12 times
// the best).
TEST(AutoFilterHill, LeavesTheFlatTopOfTheErrorCurve) {
  const size_t n = 60000;
  for (uint32_t seed : {1u, 2u, 3u, 4u}) {
    Recording r = sine(n, 0.02, seed);
    std::mt19937_64 rng(seed + 100);
    std::uniform_real_distribution<double> p01(0.0, 1.0);
    for (double& u : r.u)
      if (p01(rng) < 0.08) u += (p01(rng) < 0.5 ? -1.0 : 1.0) * 15.0 * 0.02 * p01(rng);
    const Best b = best_fixed(r, 4.0, 40000, n);
    qsmf::AutoParams<double> p = auto_params(b.F * 100.0);
    p.search = qsmf::AutoSearch::hill;
    qsmf::AutoFilter<double, 4> a{p};
    ASSERT_EQ(a.status(), qsmf::Status::ok);
    const std::vector<double> y = run(a, r.u);
    const double got = rmse(y, r.truth, 40000, n);
    std::printf("seed %u: live F %.4g (best fixed %.4g), RMSE %.4g / %.4g = %.3f, %u switches\n",
                seed, a.params().F, b.F, got, b.rmse, got / b.rmse, a.switches());
    EXPECT_LT(got / b.rmse, 1.5) << "seed " << seed;
  }
}

// A rest drives the live F down (no motion to follow), and the next motion then lags: a slow
// one (a sine of 3 at 0.2 Hz under noise of 0.2, after 20 s at rest) lags by about a noise sd,
// which breaks a run of 16 one-signed residuals every few samples, so the lag guard's run waited
// for the lag to grow. With its CUSUM of the residuals' signs too, the RMSE over the 20 s of
// motion is within 1.2 of the best fixed F's (median of six seeds; measured 1.07-1.21), where
// the run alone gave 1.21-1.80 (median 1.36).
TEST(AutoFilterHill, RaisesFSoonWhenASlowMotionFollowsARest) {
  const size_t rest = 20000, n = 40000;
  std::vector<double> ratios;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    Recording r;
    for (size_t k = 0; k < n; ++k) {
      const double t = double(k >= rest ? k - rest : 0) * kT;
      r.truth.push_back(3.0 * (1.0 - std::cos(2.0 * M_PI * 0.2 * t)));
      r.u.push_back(r.truth.back() + 0.2 * g(rng));
    }
    const Best b = best_fixed(r, 4.0, rest, n);
    qsmf::AutoParams<double> p = auto_params(qsmf::auto_start_F(1.0, 1e7));
    p.search = qsmf::AutoSearch::hill;
    qsmf::AutoFilter<double, 4> a{p};
    double F_rest = 0;
    const std::vector<double> y = run(a, r.u, rest - 1, &F_rest);
    ratios.push_back(rmse(y, r.truth, rest, n) / b.rmse);
    std::printf(
        "seed %u: live F %.4g at the end of the rest, RMSE over the motion %.3f the best "
        "fixed's (F %.4g)\n",
        seed, F_rest, ratios.back(), b.F);
    EXPECT_LT(ratios.back(), 1.3) << "seed " << seed;
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_LT(0.5 * (ratios[2] + ratios[3]), 1.2);
}

// AutoParams' default, AutoSearch::automatic: the hill search where it can (the objective value at
// a fixed alpha), else the ladder; the hill's outputs then, bit for bit.
TEST(AutoFilterHill, IsTheDefaultSearchForTheValueAtAFixedAlpha) {
  const Recording r = sine(20000, 0.2, 5);
  qsmf::AutoParams<double> p{{1e6, 4.0, kT}, 1.0, 1e7};
  p.memory_s = 4.0;
  EXPECT_EQ(p.search, qsmf::AutoSearch::automatic);
  qsmf::AutoFilter<double, 8> def{p};
  EXPECT_EQ(def.search(), qsmf::AutoSearch::hill);
  p.search = qsmf::AutoSearch::hill;
  qsmf::AutoFilter<double, 8> hill{p};
  p.search = qsmf::AutoSearch::ladder;
  qsmf::AutoFilter<double, 8> ladder{p};
  EXPECT_EQ(ladder.search(), qsmf::AutoSearch::ladder);
  const std::vector<double> y = run(def, r.u), y_hill = run(hill, r.u), y_ladder = run(ladder, r.u);
  EXPECT_EQ(y, y_hill);
  EXPECT_NE(y, y_ladder);
  EXPECT_EQ(def.switches(), hill.switches());
  p.search = qsmf::AutoSearch::automatic;
  p.objective = qsmf::AutoObjective::derivative;
  EXPECT_EQ((qsmf::AutoFilter<double, 8>{p}.search()), qsmf::AutoSearch::ladder);
  p.objective = qsmf::AutoObjective::value;
  p.adapt_alpha = true;
  EXPECT_EQ((qsmf::AutoFilter<double, 8>{p}.search()), qsmf::AutoSearch::ladder);
  EXPECT_EQ(qsmf::check(p), qsmf::Status::ok);
}

TEST(AutoFilterHill, RefusesWhatItCannotDoAndBadSamples) {
  qsmf::AutoParams<double> p = auto_params(100.0);
  p.search = qsmf::AutoSearch::hill;
  EXPECT_EQ(qsmf::check(p), qsmf::Status::ok);
  p.objective = qsmf::AutoObjective::derivative;
  EXPECT_EQ(qsmf::check(p), qsmf::Status::bad_param);
  p.objective = qsmf::AutoObjective::value;
  p.adapt_alpha = true;
  EXPECT_EQ(qsmf::check(p), qsmf::Status::bad_param);
  p.adapt_alpha = false;
  p.search = static_cast<qsmf::AutoSearch>(7);
  EXPECT_EQ(qsmf::check(p), qsmf::Status::bad_param);
  // A NaN is refused, counted, and leaves the output where it was; float builds too.
  qsmf::AutoParams<float> pf{{100.0f, 4.0f, 0.001f}, 1.0f, 1e7f};
  pf.search = qsmf::AutoSearch::hill;
  qsmf::AutoFilter<float, 4> a{pf};
  ASSERT_EQ(a.status(), qsmf::Status::ok);
  a.reset(1.0f);
  for (int k = 0; k < 1000; ++k) a.step(1.0f + 0.01f * float(k % 3));
  const float held = a.value();
  EXPECT_EQ(a.step(std::numeric_limits<float>::quiet_NaN()), held);
  EXPECT_EQ(a.rejected(), 1u);
  EXPECT_EQ(a.value(), held);
}

// step(u, dt): dt == T is step(u), bit for bit; another dt steps the live filter as Filter's
// step(u, dt) does (nothing is scored, so nothing switches), and a dt that Filter refuses is
// counted in rejected().
TEST(AutoFilter, StepsOverTimestampsAsFilterDoes) {
  const Recording r = sine(6000, 0.2, 9);
  qsmf::AutoFilter<double, 4> a{auto_params(4e4)}, b{auto_params(4e4)};
  a.reset(r.u[0]);
  b.reset(r.u[0]);
  for (size_t k = 0; k < 3000; ++k) ASSERT_EQ(a.step(r.u[k], kT), b.step(r.u[k])) << k;
  qsmf::Filter<double> f{a.params()};
  f.reset(a.value(), a.derivative());
  for (size_t k = 3000; k < r.u.size(); ++k) {
    const double dt = k % 2 == 0 ? 0.5 * kT : 1.5 * kT;
    ASSERT_EQ(a.step(r.u[k], dt), f.step(r.u[k], dt)) << k;
  }
  EXPECT_EQ(a.switches(), b.switches());
  a.step(1.0, -1.0);
  EXPECT_EQ(a.rejected(), 1u);
}

TEST(AutoFilter, RefusesBadSamplesAndHolds) {
  qsmf::AutoFilter<double, 4> a{auto_params(100.0)};
  a.reset(1.0);
  a.step(1.5);
  const double x1 = a.value();
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e308})
    EXPECT_EQ(a.step(bad), x1);
  EXPECT_EQ(a.rejected(), 3u);
}

TEST(AutoFilter, FollowsTheSetupContract) {
  using A = qsmf::AutoFilter<float, 8>;
  constexpr qsmf::AutoParams<float> good{{100.0f, 4.0f, 0.001f}, 1.0f, 1e5f};
  static_assert(A::check(good) == qsmf::Status::ok);
  qsmf::AutoParams<float> bad = good;
  bad.F_min = 200.0f;  // above the start
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_F);
  bad = good;
  bad.ratio = 1.0f;
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_param);
  bad = good;
  bad.memory_s = 0.001f;
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_param);
  bad = good;
  bad.start.alpha = 0.5f;
  EXPECT_EQ(A::check(bad), qsmf::Status::bad_alpha);
  A inert{bad};
  EXPECT_EQ(inert.status(), qsmf::Status::bad_alpha);
  inert.reset(3.0f);
  for (float u : {1.0f, 2.0f, 5.0f}) EXPECT_EQ(inert.step(u), 0.0f);
  EXPECT_EQ(inert.derivative(), 0.0f);
  EXPECT_EQ(inert.switches(), 0u);
}

}  // namespace
