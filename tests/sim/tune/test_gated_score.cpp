// The gated stage's score (Candidate::gate): the tuner scores the gated stage's velocity as it
// scores the stage's, through the tangent of the Kalman filter on the input where |u - x1| <=
// gate. Here that tangent against central differences of qsmf::GatedStage itself (the core
// filter), and the score against the truth over seeds of a sine with impulses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "qsmf/gated_stage.hpp"
#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/reference.hpp"
#include "qsmf/tune/score.hpp"
#include "score_truth.hpp"

namespace {

using namespace qsmf::tune;

// v = T x2 of qsmf::GatedStage on u, started at the first sample, the held samples (NaN) refused
// (every state holds); *d (if given) the least distance of an accepted-or-refused decision from
// the gate's edge.
std::vector<double> gated_v(const std::vector<double>& u, const std::vector<SampleClass>& cls,
                            double T, const Candidate& c, double* edge = nullptr) {
  qsmf::GatedStage<double> g{{{c.F, c.alpha, T}, c.ratio, c.gate}};
  std::vector<double> v(u.size());
  double e = HUGE_VAL;
  for (size_t k = 0; k < u.size(); ++k) {
    const double x = c.hold_sentinels && cls[k] == SampleClass::sentinel ? std::nan("") : u[k];
    if (k == 0) {
      g.reset(x);
    } else {
      g.step(x);
      if (std::isfinite(x)) e = std::fmin(e, std::fabs(std::fabs(x - g.value()) - c.gate));
    }
    v[k] = g.derivative() * T;
  }
  if (edge) *edge = e;
  return v;
}

// A sine under noise with impulses of 1 (twenty times the noise) on 3 % of the samples, which
// the gate refuses; the mask marks them (SampleClass::impulse) as the tuner's does.
struct Recording {
  std::vector<double> truth, d, u;
  std::vector<SampleClass> cls;
};
Recording impulsive_sine(size_t n, double T, double sigma, uint64_t seed) {
  qsmf::sim::Rng rng(seed);
  Recording r;
  for (size_t i = 0; i < n; ++i) {
    const double t = T * double(i);
    r.truth.push_back(std::sin(2 * M_PI * 1.5 * t));
    r.d.push_back(2 * M_PI * 1.5 * std::cos(2 * M_PI * 1.5 * t));
    const bool hit = rng.uniform(0, 1) < 0.03;
    r.u.push_back(r.truth.back() + sigma * rng.normal() +
                  (hit ? (rng.bernoulli(0.5) ? 1 : -1) : 0));
    r.cls.push_back(hit ? SampleClass::impulse : SampleClass::kept);
  }
  return r;
}

// Sums over the scored samples of sum_i lambda^i dv(k)/du(k-i) over the readings and of
// dv(k)/du(k) for readings, by central differences of GatedStage (no decision lies within 1e-4
// of the gate's edge, so the differences of 1e-7 flip none).
TEST(GatedScore, TheTangentIsTheGatedStagesOwnDerivative) {
  const size_t n = 300;
  const double T = 0.001;
  Recording r = impulsive_sine(n, T, 0.02, 11);
  r.cls[150] = r.cls[151] = SampleClass::sentinel;  // held: every state holds, the tangent decays
  const std::vector<double> dref(n, 0.0);
  const double lambda = 0.9;
  for (const auto& [F, alpha, ratio, gate] :
       {std::tuple{300.0, 2.0, 3e4, 0.15}, std::tuple{3000.0, 4.0, 1e6, 0.3},
        std::tuple{50.0, 1.5, 1e3, 0.2}}) {
    ScoreSetup s{r.u, T, r.cls, r.truth, 40, n};
    s.dref = dref;
    s.to2 = n;
    s.stein = true;
    s.lambda = lambda;
    const Candidate c{F, alpha, true, ratio, gate};
    CandidateSums got;
    score_candidates(s, {&c, 1}, {&got, 1});
    ASSERT_TRUE(got.valid);
    double edge = 0;
    const std::vector<double> v = gated_v(r.u, r.cls, T, c, &edge);
    ASSERT_GT(edge, 1e-4) << "a decision lies at the gate's edge: choose another case";
    const double h = 1e-7;
    double tv = 0, dk = 0, fit2 = 0;
    std::vector<std::vector<double>> dv(n);  // dv[j][k] = dv(k)/du(j), readings j only
    for (size_t j = 0; j < n; ++j) {
      dv[j].assign(n, 0.0);
      if (r.cls[j] != SampleClass::kept) continue;
      std::vector<double> up(r.u), dn(r.u);
      up[j] += h;
      dn[j] -= h;
      const std::vector<double> a = gated_v(up, r.cls, T, c), b = gated_v(dn, r.cls, T, c);
      for (size_t k = 0; k < n; ++k) dv[j][k] = (a[k] - b[k]) / (2 * h);
    }
    for (size_t k = 40; k < n; ++k) {
      double w = 1;
      for (size_t i = 0; i <= k; ++i, w *= lambda) tv += w * dv[k - i][k];
      dk += dv[k][k];
      fit2 += (v[k] / T) * (v[k] / T);
    }
    const std::string at = "F " + std::to_string(F) + " gate " + std::to_string(gate);
    EXPECT_NEAR(got.stage.tv, tv, 1e-5 * (1 + std::fabs(tv))) << at;
    EXPECT_NEAR(got.stage.dk, dk, 1e-5 * (1 + std::fabs(dk))) << at;
    EXPECT_NEAR(got.stage.fit2, fit2, 1e-9 * fit2) << at;  // the velocity scored is GatedStage's
  }
}

// Over 60 seeds of the impulsive sine: the gated stage's score minus the squared error it
// estimates (plus the reference's own bias terms, as in test_stage_score.cpp) is zero within 3.5
// standard errors and 5 % of the error; without the Stein terms it is off by more than 10.
TEST(GatedScore, IsUnbiasedOnAnImpulsiveSine) {
  const size_t n = 3000, seeds = 60, h = 40;
  const double T = 0.001, sigma = 0.02;
  const DerivativeKernel k = derivative_kernel(h);
  for (const auto& [F, alpha, ratio, gate] :
       {std::tuple{600.0, 1.5, 1e4, 0.12}, std::tuple{6000.0, 4.0, 1e5, 0.12},
        std::tuple{300.0, 1.0, 3e4, 0.3}}) {
    double sum = 0, sum2 = 0, mse_sum = 0, naive = 0, naive2 = 0;
    for (uint64_t seed = 1; seed <= seeds; ++seed) {
      const Recording r = impulsive_sine(n, T, sigma, seed * 7919);
      // The readings' reference: the impulses replaced by the truth's level, as the tuner
      // replaces them by its level estimate (readings_or_level).
      std::vector<double> y(r.u);
      for (size_t i = 0; i < n; ++i)
        if (r.cls[i] != SampleClass::kept) y[i] = r.truth[i];
      NoiseEstimate noise;
      noise.gamma0 = sigma * sigma;
      const std::vector<double> ref = derivative_reference(y, T, k);
      const std::vector<double> rt = derivative_reference(r.truth, T, k);
      ScoreSetup s{r.u, T, r.cls, r.truth, 300, n};
      s.dref = ref;
      s.to2 = n - h - 1;
      s.stein = true;
      s.lambda = k.lambda;
      const Candidate c{F, alpha, false, ratio, gate};
      CandidateSums est;
      score_candidates(s, {&c, 1}, {&est, 1});
      std::vector<double> x2 = gated_v(r.u, r.cls, T, c);
      for (double& v : x2) v /= T;
      const TruthTerms tt = truth_terms(x2, r.d, rt, 300, s.to2);
      const double got = sure_score_stage(est, noise, false, T, k);
      sum += got - tt.expected;
      sum2 += (got - tt.expected) * (got - tt.expected);
      mse_sum += tt.mse;
      CandidateSums no_stein = est;
      no_stein.stage.tv = no_stein.stage.dk = 0;
      const double nd = sure_score_stage(no_stein, noise, false, T, k) - tt.expected;
      naive += nd;
      naive2 += nd * nd;
    }
    const double mean = sum / double(seeds), mse = mse_sum / double(seeds);
    const double sd = std::sqrt(std::max(0.0, sum2 / double(seeds) - mean * mean));
    const std::string at = "F " + std::to_string(F) + " gate " + std::to_string(gate);
    EXPECT_LT(std::fabs(mean / (sd / std::sqrt(double(seeds)))), 3.5) << at << " " << mean;
    EXPECT_LT(std::fabs(mean), 0.05 * mse) << at;
    const double nm = naive / double(seeds);
    const double nsd = std::sqrt(std::max(0.0, naive2 / double(seeds) - nm * nm));
    EXPECT_GT(std::fabs(nm / (nsd / std::sqrt(double(seeds)))), 10) << at << " " << nm;
  }
}

// The longest run of readings the gate refused in a row (CandidateSums::Stage::longest_coast,
// what search_gated refuses candidates by) against qsmf::GatedStage's own coasted() counter,
// from the scored window on, on the impulsive sine with a step of 2 in it, which a slow qsmf takes
// long to reach.
TEST(GatedScore, TheLongestCoastIsTheGatedStagesOwn) {
  const size_t n = 3000;
  const double T = 0.001;
  Recording r = impulsive_sine(n, T, 0.02, 7);
  for (size_t k = 1500; k < n; ++k) r.u[k] += 2;
  const std::vector<double> dref(n, 0.0);
  for (const auto& [F, gate] :
       {std::pair{20.0, 0.1}, std::pair{2000.0, 0.1}, std::pair{2e5, 0.3}}) {
    ScoreSetup s{r.u, T, r.cls, r.truth, 300, n};
    s.dref = dref;
    s.to2 = n;
    s.stein = true;
    s.lambda = 0.9;
    const Candidate c{F, 2.0, false, 1e4, gate};
    CandidateSums got;
    score_candidates(s, {&c, 1}, {&got, 1});
    ASSERT_TRUE(got.valid);
    qsmf::GatedStage<double> g{{{c.F, c.alpha, T}, c.ratio, c.gate}};
    size_t run = 0, longest = 0;
    g.reset(r.u[0]);
    for (size_t k = 1; k < n; ++k) {
      const uint32_t before = g.coasted();
      g.step(r.u[k]);
      if (g.coasted() == before)
        run = 0;
      else if (r.cls[k] == SampleClass::kept && k >= 300)  // counted from the scored window on
        longest = std::max(longest, ++run);
    }
    EXPECT_EQ(got.stage.longest_coast, longest) << "F " << F;
    if (F == 20.0) {
      EXPECT_GT(longest, 300u) << "the slow qsmf's case must coast through the step";
    }
  }
}

}  // namespace
