// AutoFilter with the objective derivative against the truth it never sees: its score's
// expectation is x2's mean square error plus the reference's variance (over seeds, with a fixed
// F); on a sine under Gaussian noise, started 100 times too high and too low in F, it reaches the
// F a truth-seeing grid finds best for x2 and filters x2 about as well as that fixed filter; and it
// chooses a lower F than the objective value does, as the offline tuner's derivative objective
// does. The reference's weights are checked against numpy (reference/derivative_reference.py).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "qsmf/auto_filter.hpp"
#include "qsmf/filter.hpp"

namespace {

constexpr double kT = 0.001;

struct Recording {
  std::vector<double> truth, slope, u;
};

// A sine of amplitude 10 and frequency hz under white Gaussian noise of sd sigma.
Recording sine(size_t n, double sigma, uint32_t seed, double hz = 0.5, double phase0 = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Recording r;
  const double w = 2.0 * M_PI * hz;
  for (size_t k = 0; k < n; ++k) {
    const double t = double(k) * kT;
    r.truth.push_back(10.0 * std::sin(w * t + phase0));
    r.slope.push_back(10.0 * w * std::cos(w * t + phase0));
    r.u.push_back(r.truth.back() + sigma * g(rng));
  }
  return r;
}

double rmse(const std::vector<double>& y, const std::vector<double>& truth, size_t from,
            size_t to) {
  double s = 0;
  for (size_t k = from; k < to; ++k) s += (y[k] - truth[k]) * (y[k] - truth[k]);
  return std::sqrt(s / double(to - from));
}

// Fixed filters on a log grid of F (12 per decade), started at the first sample as qsmf-filter
// starts them; the best RMSE of x2 (or x1) over [from, to) and its F.
struct Best {
  double F, rmse;
};
Best best_fixed(const Recording& r, double alpha, size_t from, size_t to, bool of_x2) {
  Best b{0, std::numeric_limits<double>::infinity()};
  for (double e = 0.0; e <= 7.0; e += 1.0 / 12.0) {
    const double F = std::pow(10.0, e);
    qsmf::Filter<double> f{{F, alpha, kT}};
    f.reset(r.u[0]);
    std::vector<double> y(r.u.size());
    for (size_t k = 0; k < r.u.size(); ++k) {
      y[k] = f.step(r.u[k]);
      if (of_x2) y[k] = f.derivative();
    }
    const double e2 = rmse(y, of_x2 ? r.slope : r.truth, from, to);
    if (e2 < b.rmse) b = {F, e2};
  }
  return b;
}

qsmf::AutoParams<double> auto_params(double F0, qsmf::AutoObjective objective) {
  qsmf::AutoParams<double> p{{F0, 4.0, kT}, 1.0, 1e7};
  p.memory_s = 4.0;
  p.objective = objective;
  return p;
}

template <size_t K>
std::vector<double> run_x2(qsmf::AutoFilter<double, K>& a, const std::vector<double>& u) {
  std::vector<double> y(u.size());
  a.reset(u[0]);
  for (size_t k = 0; k < u.size(); ++k) {
    a.step(u[k]);
    y[k] = a.derivative();
  }
  return y;
}

TEST(AutoFilterDerivative, ReferenceWeightsAreNumpys) {
  // tests/core/reference/derivative_reference.py: w2 of the slope at 0 of the least-squares
  // quadratic through offsets 2..9 (blocks).
  using A = qsmf::AutoFilter<double, 4>;
  EXPECT_EQ(A::ref_gap, 2u);
  EXPECT_EQ(A::ref_taps, 8u);
  EXPECT_NEAR(A::reference_w2(), 0.74404761904761607, 1e-14);
  EXPECT_NEAR((qsmf::AutoFilter<float, 8>::reference_w2()), 0.74404761904761607, 1e-7);
}

// tests/core/reference/derivative_reference.py's weights: the slope at 0 of the least-squares
// quadratic through points at 2..9 (numpy's pseudo-inverse).
constexpr double kWeights[8] = {-0.54166666666666541,   -0.12500000000000028, 0.16071428571428567,
                                0.31547619047619002,    0.33928571428571347,  0.23214285714285679,
                                -0.0059523809523809521, -0.37499999999999922};

// The reference made of the truth's block means (B readings each, centred 2..9 blocks after k):
// what the filter's reference is with the noise taken out.
double clean_reference(const std::vector<double>& truth, size_t k, size_t B) {
  double r = 0;
  for (size_t j = 0; j < 8; ++j) {
    const size_t centre = k + (2 + j) * B;
    double m = 0;
    for (size_t i = centre - (B - 1) / 2; i <= centre + (B - 1) / 2; ++i) m += truth[i];
    r += kWeights[j] * m / double(B);
  }
  return r / (double(B) * kT);
}

// The score, (x2(k) - ref(k))^2 with ref made of later readings only, has the expectation
// E (x2(k) - ref_clean(k))^2 + sigma^2 w2 / (B^3 T^2) for white noise, ref_clean the same FIR over
// the truth: the reference's noise is independent of x2(k)'s. That is x2's mean square error
// plus a constant, up to the reference's bias (ref_clean less the truth's slope: its third
// derivative times T^2 B^2 sum w t^3 / 6; the printout shows both). Over seeds (random phases) at
// a fixed F, the mean of the raw score (live_error() with the filter's own estimate of the
// constant added back) must be that, with the constant from the true sigma. live_error() itself
// is printed too: where the constant dwarfs the MSE a small error in the noise estimate moves it
// much (the constant only scales the switching margin; the ranking takes differences).
TEST(AutoFilterDerivative, ScoreExpectsTheMeanSquareErrorOfX2PlusAConstant) {
  const size_t n = 30000, from = 10000;  // scored from the first epoch's end, memory_s / 4
  const double sigma = 0.2;
  for (double F : {200.0, 562.0, 5000.0}) {
    double sum = 0, sum2 = 0, sum_expect = 0, sum_mse = 0, sum_live = 0;
    const int seeds = 24;
    for (int seed = 1; seed <= seeds; ++seed) {
      const Recording r = sine(n, sigma, uint32_t(seed), 0.5, 0.37 * seed);
      qsmf::AutoParams<double> p = auto_params(F, qsmf::AutoObjective::derivative);
      p.F_min = p.F_max = F;  // one F: every rung is F, no switch changes it
      p.memory_s = 40.0;      // a long forgetting mean: about the score over [from, n)
      p.margin = 0.99;
      using A = qsmf::AutoFilter<double, 4>;
      A a{p};
      ASSERT_EQ(a.status(), qsmf::Status::ok);
      const std::vector<double> x2 = run_x2(a, r.u);
      EXPECT_EQ(a.switches(), 0u);
      const size_t B = a.reference_block();
      const double scale = A::reference_w2() / (double(B * B * B) * kT * kT);
      const double raw = a.live_error() + a.noise_variance() * scale;
      sum += raw;
      sum2 += raw * raw;
      double e2 = 0;
      size_t m = 0;
      for (size_t k = from; k + 10 * B < n; ++k, ++m)
        e2 += std::pow(x2[k] - clean_reference(r.truth, k, B), 2);
      sum_expect += e2 / double(m) + sigma * sigma * scale;
      sum_mse += std::pow(rmse(x2, r.slope, from, n), 2);
      sum_live += a.live_error();
      if (seed == 1) std::printf("F %g: B %zu, the constant %.4g\n", F, B, sigma * sigma * scale);
    }
    const double mean = sum / seeds, expect = sum_expect / seeds;
    const double se = std::sqrt((sum2 / seeds - mean * mean) / (seeds - 1));
    std::printf(
        "F %g: mean score %.4g (standard error %.3g), expected %.4g; x2's MSE %.4g, "
        "live_error %.4g\n",
        F, mean, se, expect, sum_mse / seeds, sum_live / seeds);
    EXPECT_LT(std::fabs(mean - expect), 3.0 * se + 0.01 * expect) << "F " << F;
  }
}

// Correlated noise: the reference starts at least 2 samples after k, so noise correlated at lag 1
// (moving average e(k) = (w(k) + w(k-1)) / sqrt 2) leaves it independent of x2(k): the score
// still expects x2's error against the clean reference plus the reference's own noise variance
// (measured here on the noise alone, the FIR of its block means). Noise correlated over longer
// lags (AR(1), rho = 0.9) couples them; the printout shows by how much.
TEST(AutoFilterDerivative, ScoreUnbiasedForNoiseCorrelatedAtLagOne) {
  const size_t n = 30000, from = 10000;
  const double F = 562.0;
  for (double rho : {-1.0, 0.9}) {  // -1: the moving average; else AR(1) with this rho
    double sum = 0, sum2 = 0, sum_expect = 0;
    const int seeds = 24;
    for (int seed = 1; seed <= seeds; ++seed) {
      Recording r = sine(n, 0.0, uint32_t(seed), 0.5, 0.37 * seed);
      std::mt19937_64 rng(uint64_t(seed) + 1000);
      std::normal_distribution<double> g(0.0, 0.2);
      std::vector<double> e(n);
      double w_prev = g(rng), a = 0;
      for (size_t k = 0; k < n; ++k) {
        const double w = g(rng);
        a = rho * a + std::sqrt(1 - rho * rho) * w;
        e[k] = rho < 0 ? (w + w_prev) / std::sqrt(2.0) : a;
        w_prev = w;
        r.u[k] = r.truth[k] + e[k];
      }
      qsmf::AutoParams<double> p = auto_params(F, qsmf::AutoObjective::derivative);
      p.F_min = p.F_max = F;
      p.memory_s = 40.0;
      p.margin = 0.99;
      using A = qsmf::AutoFilter<double, 4>;
      A af{p};
      const std::vector<double> x2 = run_x2(af, r.u);
      const size_t B = af.reference_block();
      const double scale = A::reference_w2() / (double(B * B * B) * kT * kT);
      const double raw = af.live_error() + af.noise_variance() * scale;
      sum += raw;
      sum2 += raw * raw;
      double e2 = 0, v = 0;
      size_t m = 0;
      for (size_t k = from; k + 10 * B < n; ++k, ++m) {
        e2 += std::pow(x2[k] - clean_reference(r.truth, k, B), 2);
        v += std::pow(clean_reference(e, k, B), 2);
      }
      sum_expect += (e2 + v) / double(m);
    }
    const double mean = sum / seeds, expect = sum_expect / seeds;
    const double se = std::sqrt((sum2 / seeds - mean * mean) / (seeds - 1));
    std::printf("%s: mean score %.4g (standard error %.3g), expected if independent %.4g\n",
                rho < 0 ? "moving average (lag 1)" : "AR(1) rho 0.9", mean, se, expect);
    if (rho < 0) { EXPECT_LT(std::fabs(mean - expect), 3.0 * se + 0.01 * expect); }
  }
}

// Started 100 times too high and 10 times too low in F, the objective derivative must reach the
// F a truth-seeing grid finds best for x2 (within a factor 3), filter x2 within 15 % of that
// fixed filter's RMSE, and end far below the objective value's F, as the grid's bests are (x2's
// best F is about 70 times lower than x1's here: x2 wants more smoothing).
template <size_t K> void reaches_the_best_x2(double ratio) {
  const size_t n = 60000;  // 60 s; judged over the last 20
  for (uint32_t seed : {1u, 2u}) {
    const Recording r = sine(n, 0.2, seed);
    const Best b = best_fixed(r, 4.0, 40000, n, true);
    const Best b1 = best_fixed(r, 4.0, 40000, n, false);
    EXPECT_GT(b1.F / b.F, 10.0);
    for (double start : {b.F * 100.0, b.F / 10.0}) {
      qsmf::AutoParams<double> p = auto_params(start, qsmf::AutoObjective::derivative);
      p.ratio = ratio;
      p.memory_s = 10.0;
      qsmf::AutoFilter<double, K> a{p};
      ASSERT_EQ(a.status(), qsmf::Status::ok);
      const std::vector<double> y = run_x2(a, r.u);
      const double got = rmse(y, r.slope, 40000, n);
      p.objective = qsmf::AutoObjective::value;
      qsmf::AutoFilter<double, K> v{p};
      run_x2(v, r.u);
      std::printf(
          "K %zu seed %u start F %.4g: live F %.4g (best fixed for x2 %.4g), x2 RMSE %.4g / "
          "%.4g = %.3f, %u switches; objective value: F %.4g (best fixed for x1 %.4g)\n",
          K, seed, start, a.params().F, b.F, got, b.rmse, got / b.rmse, a.switches(), v.params().F,
          b1.F);
      EXPECT_LT(std::fabs(std::log(a.params().F / b.F)), std::log(3.0)) << "start " << start;
      EXPECT_LT(got / b.rmse, 1.15) << "start " << start;
      EXPECT_GT(v.params().F / a.params().F, 10.0) << "start " << start;
    }
  }
}

TEST(AutoFilterDerivative, ReachesTheBestFixedTuningForX2FromFarAboveAndBelow) {
  reaches_the_best_x2<4>(4.0);
}
TEST(AutoFilterDerivative, EightCandidatesReachTheBestFixedTuningForX2) {
  reaches_the_best_x2<8>(2.0);
}

// Float, K = 8, as on the Cortex-M4F: the same result from 100 times too high, its state within
// 1 KiB (issue 21's target).
TEST(AutoFilterDerivative, FloatEightCandidatesWithinOneKibibyte) {
  static_assert(sizeof(qsmf::AutoFilter<float, 8>) <= 1024);
  std::printf("sizeof AutoFilter<float, 8> %zu, <float, 4> %zu\n",
              sizeof(qsmf::AutoFilter<float, 8>), sizeof(qsmf::AutoFilter<float, 4>));
  const size_t n = 60000;
  const Recording r = sine(n, 0.2, 1);
  const Best b = best_fixed(r, 4.0, 40000, n, true);
  qsmf::AutoParams<float> p{{float(b.F * 100.0), 4.0f, float(kT)}, 1.0f, 1e7f};
  p.ratio = 2.0f;
  p.objective = qsmf::AutoObjective::derivative;
  qsmf::AutoFilter<float, 8> a{p};
  ASSERT_EQ(a.status(), qsmf::Status::ok);
  std::vector<double> y(n);
  a.reset(float(r.u[0]));
  for (size_t k = 0; k < n; ++k) {
    a.step(float(r.u[k]));
    y[k] = double(a.derivative());
  }
  const double got = rmse(y, r.slope, 40000, n);
  std::printf("float K 8: live F %.4g (best fixed for x2 %.4g), x2 RMSE %.4g / %.4g = %.3f\n",
              double(a.params().F), b.F, got, b.rmse, got / b.rmse);
  EXPECT_LT(got / b.rmse, 1.15);
}

}  // namespace
