// The objectives derivative and both (issue 20): the references (reference.hpp) are exact where
// they must be, x2's score is unbiased up to its reference's known bias, its tangent is the
// filter's own derivative, and the tuner's choice for x2 is good where the truth is known.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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

TEST(Reference, IsExactForQuadraticsAndLines) {
  const double T = 0.002;
  for (size_t h : {4u, 11u, 64u, 300u}) {
    const DerivativeKernel k = derivative_kernel(h);
    std::vector<double> y(2000), d(2000);
    for (size_t i = 0; i < y.size(); ++i) {
      const double t = T * double(i);
      y[i] = 3 - 2 * t + 40 * t * t;
      d[i] = -2 + 80 * t;
    }
    const std::vector<double> r = derivative_reference(y, T, k);
    // Once the held y(0) of the past has decayed (30 time constants), and up to the last h.
    for (size_t i = 30 * h / 2 + 1; i + h < y.size(); ++i)
      ASSERT_NEAR(r[i], d[i], 1e-6 * (1 + std::fabs(d[i]))) << "h " << h << " at " << i;
    EXPECT_TRUE(std::isnan(r[y.size() - 1]));
    EXPECT_GT(k.var0, 0);
    const ValueKernel v = value_kernel(h);
    double sum = 0;
    for (double w : v.w) sum += w;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    std::vector<double> line(500);
    for (size_t i = 0; i < line.size(); ++i) line[i] = 5 + 0.25 * double(i);
    const std::vector<double> r0 = value_reference(line, v);
    for (size_t i = 0; i + v.gap + h <= line.size(); ++i) ASSERT_NEAR(r0[i], line[i], 1e-9);
  }
}

TEST(Reference, ItsNoiseIsTheKernelsVariance) {
  // r of white noise has the variance g0 var0 / T^2 the score subtracts.
  const double T = 0.001, sigma = 0.1;
  const DerivativeKernel k = derivative_kernel(32);
  qsmf::sim::Rng rng(5);
  std::vector<double> y(200000);
  for (double& x : y) x = sigma * rng.normal();
  const std::vector<double> r = derivative_reference(y, T, k);
  double s = 0;
  size_t n = 0;
  for (size_t i = 1000; i + 40 < y.size(); ++i, ++n) s += r[i] * r[i];
  // The references of neighbouring samples share most of their taps: about 4000 independent
  // values, so the variance is known to about 2 % (1 standard error).
  EXPECT_NEAR(s / double(n) / (sigma * sigma * k.var0 / (T * T)), 1.0, 0.08);
}

TEST(Reference, ItsWidthFollowsTheSignalAgainstTheNoise) {
  // More noise, or a slower signal, wants a wider reference.
  auto width = [](double sigma, double freq) {
    const double T = 0.001;
    qsmf::sim::Rng rng(9);
    std::vector<double> y(20000);
    for (size_t i = 0; i < y.size(); ++i)
      y[i] = std::sin(2 * M_PI * freq * T * double(i)) + sigma * rng.normal();
    return choose_width(ReferenceKind::derivative, y, T, sigma * sigma, 0, 2000, y.size()).h;
  };
  EXPECT_LT(width(0.001, 1), width(0.05, 1));
  EXPECT_LT(width(0.01, 5), width(0.01, 0.5));
}

// x2's tangent (score.hpp) against central differences of the filter itself: sum over the
// scored samples of sum_i lambda^i dv(k)/du(k-i) and of D(k).
TEST(DerivativeScore, TheTangentIsTheFiltersOwnDerivative) {
  const size_t n = 240;
  const double T = 0.001;
  qsmf::sim::Rng rng(3);
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k)
    u[k] = std::sin(2 * M_PI * 2 * T * double(k)) + 0.02 * rng.normal();
  const std::vector<SampleClass> cls(n, SampleClass::kept);
  const std::vector<double> level(u), dref(n, 0.0);
  const double lambda = 0.9;
  for (const auto& [F, alpha] :
       {std::pair{300.0, 2.0}, std::pair{3000.0, 4.0}, std::pair{50.0, 1.5}}) {
    ScoreSetup s{u, T, cls, level, 40, n};
    s.dref = dref;
    s.to2 = n;
    s.stein = true;
    s.lambda = lambda;
    const Candidate c{F, alpha, false};
    CandidateSums got;
    score_candidates(s, {&c, 1}, {&got, 1});
    // v(k) = T x2(k) of the registry's filter, as qsmf-filter runs it.
    auto v_of = [&](const std::vector<double>& x) {
      std::vector<double> x2;
      run_filter(x, cls, T, c, &x2);
      for (double& d : x2) d *= T;
      return x2;
    };
    const double h = 1e-7;
    double tv = 0, dk = 0;
    std::vector<std::vector<double>> dv(n);  // dv[j][k] = dv(k)/du(j)
    for (size_t j = 0; j < n; ++j) {
      std::vector<double> up(u), dn(u);
      up[j] += h;
      dn[j] -= h;
      const std::vector<double> a = v_of(up), b = v_of(dn);
      dv[j].resize(n);
      for (size_t k = 0; k < n; ++k) dv[j][k] = (a[k] - b[k]) / (2 * h);
    }
    for (size_t k = 40; k < n; ++k) {
      double w = 1;
      for (size_t i = 0; i <= k; ++i, w *= lambda) tv += w * dv[k - i][k];
      dk += dv[k][k];
    }
    EXPECT_NEAR(got.tv, tv, 1e-5 * (1 + std::fabs(tv))) << "F " << F << " alpha " << alpha;
    EXPECT_NEAR(got.dk, dk, 1e-5 * (1 + std::fabs(dk))) << "F " << F << " alpha " << alpha;
    EXPECT_FALSE(got.x2_unstable);
  }
}

// Over seeds: the score minus what it estimates. E[score] = E[(x2 - s')^2] + mean(b^2)
// - 2 mean(b e2), b the reference's bias (its output on the truth minus the truth's derivative),
// whatever the noise does: the Stein terms remove the noise the reference shares with x2.
struct Bias {
  double z = 0, mean_diff = 0, mean_mse = 0;
};
Bias derivative_bias(bool ma1, bool stein, double F, double alpha) {
  const size_t n = 3000, seeds = 60, h = 40;
  const double T = 0.001, sigma = 0.02;
  const DerivativeKernel k = derivative_kernel(h);
  double sum = 0, sum2 = 0, mse_sum = 0;
  for (uint64_t seed = 1; seed <= seeds; ++seed) {
    qsmf::sim::Rng rng(seed * 104729);
    std::vector<double> truth(n), d(n), u(n);
    double prev = sigma * rng.normal();
    for (size_t i = 0; i < n; ++i) {
      const double t = T * double(i);
      truth[i] = std::sin(2 * M_PI * 1.5 * t);
      d[i] = 2 * M_PI * 1.5 * std::cos(2 * M_PI * 1.5 * t);
      const double w = sigma * rng.normal();
      u[i] = truth[i] + (ma1 ? w - prev : w);
      prev = w;
    }
    NoiseEstimate noise;  // the true covariances: this tests the estimator, not the estimate
    noise.gamma0 = ma1 ? 2 * sigma * sigma : sigma * sigma;
    noise.gamma1 = ma1 ? -sigma * sigma : 0.0;
    const std::vector<double> r = derivative_reference(u, T, k);
    const std::vector<double> rt = derivative_reference(truth, T, k);  // its bias
    const std::vector<SampleClass> kept(n, SampleClass::kept);
    ScoreSetup s{u, T, kept, truth, 300, n};
    s.dref = r;
    s.to2 = n - h - 1;
    s.stein = stein;
    s.lambda = k.lambda;
    const Candidate c{F, alpha, false};
    CandidateSums est;
    score_candidates(s, {&c, 1}, {&est, 1});
    std::vector<double> x2;
    run_filter(u, kept, T, c, &x2);
    const TruthTerms tt = truth_terms(x2, d, rt, 300, s.to2);
    const double expected = tt.expected;
    const double got = sure_score_d(est, noise, true, T, k);
    sum += got - expected;
    sum2 += (got - expected) * (got - expected);
    mse_sum += tt.mse;
  }
  Bias b;
  b.mean_diff = sum / double(seeds);
  const double sd = std::sqrt(std::max(0.0, sum2 / double(seeds) - b.mean_diff * b.mean_diff));
  b.z = b.mean_diff / (sd / std::sqrt(double(seeds)));
  b.mean_mse = mse_sum / double(seeds);
  return b;
}

TEST(DerivativeScore, IsUnbiasedForWhiteAndDifferencedNoise) {
  for (bool ma1 : {false, true})
    for (const auto& [F, alpha] :
         {std::pair{60.0, 2.0}, std::pair{600.0, 1.5}, std::pair{6000.0, 4.0}}) {
      const Bias b = derivative_bias(ma1, true, F, alpha);
      EXPECT_LT(std::fabs(b.z), 3.5) << (ma1 ? "MA(1)" : "white") << " F " << F << " mean diff "
                                     << b.mean_diff << " mse " << b.mean_mse;
      EXPECT_LT(std::fabs(b.mean_diff), 0.05 * b.mean_mse) << "F " << F;
    }
}

TEST(DerivativeScore, NeedsTheSteinTermsOfItsPast) {
  // Without them the noise x2 shares with the reference's past makes the filters that follow the
  // input look better than they are.
  const Bias b = derivative_bias(false, false, 6000.0, 4.0);
  EXPECT_GT(std::fabs(b.z), 10) << "mean diff " << b.mean_diff << " mse " << b.mean_mse;
}

TEST(DerivativeScore, MarksExpandingCandidatesUnstable) {
  // alpha = 1 at a high F chatters between its bounds; its linearisation expands, and the Stein
  // terms of a long past are then no estimate.
  const size_t n = 3000;
  const double T = 0.001;
  qsmf::sim::Rng rng(11);
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k)
    u[k] = std::sin(2 * M_PI * T * double(k)) + 0.02 * rng.normal() +
           (rng.uniform(0, 1) < 0.08 ? rng.uniform(-0.3, 0.3) : 0.0);
  const std::vector<SampleClass> cls(n, SampleClass::kept);
  const DerivativeKernel k = derivative_kernel(80);
  const std::vector<double> r = derivative_reference(u, T, k);
  ScoreSetup s{u, T, cls, u, 300, n};
  s.dref = r;
  s.to2 = n - 81;
  s.stein = true;
  s.lambda = k.lambda;
  const std::vector<Candidate> c{{2000.0, 1.0, false}, {2000.0, 2.0, false}};
  std::vector<CandidateSums> out(2);
  score_candidates(s, c, out);
  EXPECT_TRUE(out[0].x2_unstable);
  EXPECT_TRUE(std::isinf(sure_score_d(out[0], {0.0004, 0, 0, {1, 0, 0, 0}}, false, T, k)));
  EXPECT_FALSE(out[1].x2_unstable);
}

std::vector<double> sine(size_t n, double sigma, uint64_t seed, std::vector<double>& truth,
                         std::vector<double>& d) {
  qsmf::sim::Rng rng(seed);
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k) {
    const double w = 2 * M_PI * 0.7e-3;
    truth.push_back(20 + 10 * std::sin(w * double(k)));
    d.push_back(10 * w / 0.001 * std::cos(w * double(k)));
    u[k] = truth[k] + sigma * rng.normal();
  }
  return u;
}

TEST(TuneDerivative, ChoosesWellForX2AndEstimatesItsError) {
  std::vector<double> truth, d;
  const std::vector<double> u = sine(8000, 0.05, 3, truth, d);
  Options o;
  o.objective = Objective::derivative;
  const Result r = tune(u, 0.001, o);
  EXPECT_EQ(r.objective, Objective::derivative);
  const std::vector<SampleClass> cls(u.size(), SampleClass::kept);
  auto rmse2 = [&](double F, double alpha) {
    std::vector<double> x2;
    run_filter(u, cls, 0.001, {F, alpha, false}, &x2);
    double mse = 0;
    for (size_t k = 800; k < u.size(); ++k) mse += (x2[k] - d[k]) * (x2[k] - d[k]);
    return std::sqrt(mse / double(u.size() - 800));
  };
  double best = std::numeric_limits<double>::infinity();
  for (double e = 0; e < 6; e += 1.0 / 24)
    for (double a : {1.0, 1.5, 2.0, 3.0, 4.0}) best = std::fmin(best, rmse2(std::pow(10.0, e), a));
  const double got = rmse2(r.F, r.alpha);
  EXPECT_LT(got, 1.05 * best);
  EXPECT_NEAR(r.diag.expected_rmse_x2 / got, 1.0, 0.2);
  // The value's choice is far worse for x2, and its own F much higher.
  const Result v = tune(u, 0.001);
  EXPECT_GT(rmse2(v.F, v.alpha), 2 * got);
  EXPECT_GT(v.F, 3 * r.F);
  EXPECT_GT(v.diag.expected_rmse_x2, 2 * r.diag.expected_rmse_x2);
  EXPECT_GT(r.diag.derivative_window, 8u);
}

TEST(TuneBoth, GivesTheCompromiseAndBothChoices) {
  std::vector<double> truth, d;
  const std::vector<double> u = sine(8000, 0.05, 4, truth, d);
  Options o;
  o.objective = Objective::both;
  const Result b = tune(u, 0.001, o);
  o.objective = Objective::value;
  const Result v = tune(u, 0.001, o);
  o.objective = Objective::derivative;
  const Result dr = tune(u, 0.001, o);
  // The compromise lies between the two objectives' own F, and says how close it got.
  EXPECT_LE(b.F, v.F * 1.01);
  EXPECT_GE(b.F, dr.F * 0.99);
  EXPECT_GE(b.both.x1_ratio, 1.0);
  EXPECT_GE(b.both.x2_ratio, 1.0);
  EXPECT_EQ(b.both.served, std::max(b.both.x1_ratio, b.both.x2_ratio) <= o.both_tolerance);
  // Its record of each objective's own choice is at least as good as that objective's.
  EXPECT_LE(b.both.value.expected_rmse_x1, v.diag.expected_rmse * 1.001);
  EXPECT_LE(b.both.derivative.expected_rmse_x2, dr.diag.expected_rmse_x2 * 1.001);
  const std::string json = to_json(b);
  for (const char* key : {"\"objective\": \"both\"", "\"expected_rmse_x2\"", "\"expected_lag_s\"",
                          "\"both\": {\"served\"", "\"value\": {\"F\"", "\"derivative\": {\"F\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  if (!b.both.served) {
    bool warned = false;
    for (const auto& w : b.warnings) warned = warned || w.find("no single (F, alpha)") == 0;
    EXPECT_TRUE(warned);
    EXPECT_NE(to_ini(b).find("the derivative's own choice: F = "), std::string::npos);
  }
  EXPECT_NE(to_text(b).find("objective  both"), std::string::npos);
}

}  // namespace
