// The velocity stage's score (issue 23): the tuner scores the stage's velocity as it scores x2
// (score.hpp), through the Kalman filter's tangent on x1's. Here that tangent against central
// differences of the registry's velocity stage itself (what qsmf-filter --velocity-stage runs),
// the score against the truth over seeds, and the choice the tuner makes with it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/format.hpp"
#include "qsmf/tune/reference.hpp"
#include "qsmf/tune/score.hpp"
#include "qsmf/tune/tune.hpp"
#include "score_truth.hpp"

namespace {

using namespace qsmf::tune;

// Sum over the scored samples of sum_i lambda^i dv_K(k)/du(k-i) and of dv_K(k)/du(k), v_K = T x2
// of the stage, by central differences of the registry's stage.
TEST(StageScore, TheTangentIsTheStagesOwnDerivative) {
  const size_t n = 240;
  const double T = 0.001;
  qsmf::sim::Rng rng(7);
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k)
    u[k] = std::sin(2 * M_PI * 2 * T * double(k)) + 0.02 * rng.normal();
  std::vector<SampleClass> cls(n, SampleClass::kept);
  cls[100] = cls[101] = SampleClass::sentinel;  // held: both filters hold, the tangent decays
  const std::vector<double> level(u), dref(n, 0.0);
  const double lambda = 0.9;
  for (const auto& [F, alpha, ratio] :
       {std::tuple{300.0, 2.0, 3e4}, std::tuple{3000.0, 4.0, 1e6}, std::tuple{50.0, 1.5, 1e3}}) {
    ScoreSetup s{u, T, cls, level, 40, n};
    s.dref = dref;
    s.to2 = n;
    s.stein = true;
    s.lambda = lambda;
    const Candidate c{F, alpha, true, ratio};
    CandidateSums got;
    score_candidates(s, {&c, 1}, {&got, 1});
    ASSERT_TRUE(got.valid);
    auto v_of = [&](const std::vector<double>& x) {
      std::vector<double> x2;
      run_stage(x, cls, T, c, &x2);
      for (double& d : x2) d *= T;
      return x2;
    };
    const double h = 1e-7;
    std::vector<std::vector<double>> dv(n);  // dv[j][k] = dv(k)/du(j)
    for (size_t j = 0; j < n; ++j) {
      std::vector<double> up(u), dn(u);
      up[j] += h;
      dn[j] -= h;
      const std::vector<double> a = v_of(up), b = v_of(dn);
      dv[j].resize(n);
      for (size_t k = 0; k < n; ++k) dv[j][k] = (a[k] - b[k]) / (2 * h);
    }
    double tv = 0, dk = 0, fit2 = 0;
    const std::vector<double> v = v_of(u);
    for (size_t k = 40; k < n; ++k) {
      double w = 1;
      for (size_t i = 0; i <= k; ++i, w *= lambda) tv += w * dv[k - i][k];
      dk += dv[k][k];
      fit2 += (v[k] / T) * (v[k] / T);
    }
    const std::string at = "F " + std::to_string(F) + " ratio " + std::to_string(ratio);
    EXPECT_NEAR(got.stage.tv, tv, 1e-5 * (1 + std::fabs(tv))) << at;
    EXPECT_NEAR(got.stage.dk, dk, 1e-5 * (1 + std::fabs(dk))) << at;
    // The velocity scored is the stage's, bit for bit (dref = 0).
    EXPECT_EQ(got.stage.fit2, fit2) << at;
    EXPECT_FALSE(got.x2_unstable);
  }
}

// Over 60 seeds of a sine under white noise: the stage's score minus the squared error it
// estimates (plus the reference's own bias terms, as for x2 in test_derivative.cpp) is zero
// within 3.5 standard errors and 5 % of the error; without the Stein terms it is off by more than
// 10 standard errors.
TEST(StageScore, IsUnbiasedForWhiteNoise) {
  const size_t n = 3000, seeds = 60, h = 40;
  const double T = 0.001, sigma = 0.02;
  const DerivativeKernel k = derivative_kernel(h);
  for (const auto& [F, alpha, ratio] :
       {std::tuple{600.0, 1.5, 1e4}, std::tuple{6000.0, 4.0, 1e5}, std::tuple{60000.0, 1.0, 3e6}}) {
    double sum = 0, sum2 = 0, mse_sum = 0, naive = 0, naive2 = 0;
    for (uint64_t seed = 1; seed <= seeds; ++seed) {
      qsmf::sim::Rng rng(seed * 7919);
      std::vector<double> truth(n), d(n), u(n);
      for (size_t i = 0; i < n; ++i) {
        const double t = T * double(i);
        truth[i] = std::sin(2 * M_PI * 1.5 * t);
        d[i] = 2 * M_PI * 1.5 * std::cos(2 * M_PI * 1.5 * t);
        u[i] = truth[i] + sigma * rng.normal();
      }
      NoiseEstimate noise;
      noise.gamma0 = sigma * sigma;
      const std::vector<double> r = derivative_reference(u, T, k);
      const std::vector<double> rt = derivative_reference(truth, T, k);
      const std::vector<SampleClass> kept(n, SampleClass::kept);
      ScoreSetup s{u, T, kept, truth, 300, n};
      s.dref = r;
      s.to2 = n - h - 1;
      s.stein = true;
      s.lambda = k.lambda;
      const Candidate c{F, alpha, false, ratio};
      CandidateSums est;
      score_candidates(s, {&c, 1}, {&est, 1});
      std::vector<double> x2;
      run_stage(u, kept, T, c, &x2);
      const TruthTerms tt = truth_terms(x2, d, rt, 300, s.to2);
      const double expected = tt.expected;
      const double got = sure_score_stage(est, noise, false, T, k);
      sum += got - expected;
      sum2 += (got - expected) * (got - expected);
      mse_sum += tt.mse;
      CandidateSums no_stein = est;
      no_stein.stage.tv = no_stein.stage.dk = 0;
      const double nd = sure_score_stage(no_stein, noise, false, T, k) - expected;
      naive += nd;
      naive2 += nd * nd;
    }
    const double mean = sum / double(seeds), mse = mse_sum / double(seeds);
    const double sd = std::sqrt(std::max(0.0, sum2 / double(seeds) - mean * mean));
    const std::string at = "F " + std::to_string(F) + " ratio " + std::to_string(ratio);
    EXPECT_LT(std::fabs(mean / (sd / std::sqrt(double(seeds)))), 3.5) << at << " " << mean;
    EXPECT_LT(std::fabs(mean), 0.05 * mse) << at;
    const double nm = naive / double(seeds);
    const double nsd = std::sqrt(std::max(0.0, naive2 / double(seeds) - nm * nm));
    EXPECT_GT(std::fabs(nm / (nsd / std::sqrt(double(seeds)))), 10) << at << " " << nm;
  }
}

}  // namespace
