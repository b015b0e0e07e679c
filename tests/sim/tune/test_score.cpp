// The scoring loop (qsmf/tune/score.hpp): its sums against an independent Python evaluation of
// (21) with finite-difference derivatives (reference/score_reference.py), and the property the
// method rests on: Stein's unbiased risk estimate averages to the true mean square error.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/score.hpp"

namespace {

using namespace qsmf::tune;

struct GoldenCase {
  double T = 0;
  size_t from = 0, to = 0;
  std::vector<double> u, level;
  std::vector<SampleClass> cls;
  std::vector<Candidate> cands;
  std::vector<CandidateSums> expect;
};

GoldenCase load(const std::string& name) {
  std::ifstream f(std::string(QSMF_TUNE_GOLDEN) + "/score_" + name + ".txt");
  EXPECT_TRUE(f.good()) << name;
  GoldenCase g;
  std::string line, word;
  auto next = [&]() {
    do std::getline(f, line);
    while (f && (line.empty() || line[0] == '#'));
    return std::istringstream(line);
  };
  {
    auto s = next();
    s >> word >> g.T >> word >> g.from >> word >> g.to;
  }
  size_t n = 0, m = 0;
  next() >> word >> n;
  for (size_t i = 0; i < n; ++i) {
    auto s = next();
    std::string u, lv, c;
    s >> u >> lv >> c;
    g.u.push_back(std::strtod(u.c_str(), nullptr));  // strtod reads "nan"
    g.level.push_back(std::strtod(lv.c_str(), nullptr));
    g.cls.push_back(c == "k"   ? SampleClass::kept
                    : c == "i" ? SampleClass::impulse
                    : c == "s" ? SampleClass::sentinel
                               : SampleClass::nonfinite);
  }
  next() >> word >> m;
  for (size_t i = 0; i < m; ++i) {
    auto s = next();
    Candidate c;
    int hold = 0;
    CandidateSums e;
    s >> c.F >> c.alpha >> hold >> e.kept >> e.masked >> e.fit >> e.d >> e.e >> e.pred >> e.dprev >>
        e.off;
    c.hold_sentinels = hold != 0;
    e.valid = true;
    g.cands.push_back(c);
    g.expect.push_back(e);
  }
  return g;
}

void near_rel(double got, double want, double rel, double abs_tol, const std::string& what) {
  EXPECT_LE(std::fabs(got - want), rel * std::fabs(want) + abs_tol)
      << what << ": got " << got << ", want " << want;
}

TEST(ScoreGolden, SumsAgreeWithTheIndependentReference) {
  for (const char* name : {"impulses", "sentinels", "nonfinite"}) {
    const GoldenCase g = load(name);
    ScoreSetup s;
    s.u = g.u;
    s.T = g.T;
    s.cls = g.cls;
    s.level = g.level;
    s.from = g.from;
    s.to = g.to;
    std::vector<CandidateSums> got(g.cands.size());
    score_candidates(s, g.cands, got);
    for (size_t i = 0; i < g.cands.size(); ++i) {
      const std::string what = std::string(name) + " F " + std::to_string(g.cands[i].F) +
                               " alpha " + std::to_string(g.cands[i].alpha) + " hold " +
                               std::to_string(g.cands[i].hold_sentinels);
      const CandidateSums& a = got[i];
      const CandidateSums& e = g.expect[i];
      EXPECT_TRUE(a.valid) << what;
      EXPECT_EQ(a.kept, e.kept) << what;
      EXPECT_EQ(a.masked, e.masked) << what;
      // The trajectories differ only by rounding ((21) as written against the core's form).
      near_rel(a.fit, e.fit, 1e-9, 1e-12, what + " fit");
      near_rel(a.pred, e.pred, 1e-9, 1e-12, what + " pred");
      near_rel(a.off, e.off, 1e-9, 1e-12, what + " off");
      // Closed-form derivatives against central differences (h = 1e-6 relative).
      near_rel(a.d, e.d, 1e-6, 1e-6, what + " d");
      near_rel(a.e, e.e, 1e-6, 1e-6, what + " e");
      near_rel(a.dprev, e.dprev, 1e-6, 1e-6, what + " dprev");
    }
  }
}

TEST(Score, InvalidParametersAreMarkedNotScored) {
  const std::vector<double> u(50, 1.0), lv(50, 1.0);
  const std::vector<SampleClass> cls(50, SampleClass::kept);
  ScoreSetup s{u, 0.001, cls, lv, 0, 50};
  const std::vector<Candidate> c{{-1.0, 2.0, false}, {100.0, 0.5, false}, {100.0, 2.0, false}};
  std::vector<CandidateSums> out(3);
  score_candidates(s, c, out);
  EXPECT_FALSE(out[0].valid);
  EXPECT_FALSE(out[1].valid);
  EXPECT_TRUE(out[2].valid);
  EXPECT_TRUE(std::isinf(sure_score(out[0], {}, false)));
  EXPECT_EQ(out[2].kept, 50u);
}

// Mean over seeds of (score - true MSE) for noise with known covariances, in units of its
// standard error, and the mean true MSE.
struct Bias {
  double z = 0, mean_mse = 0, mean_diff = 0;
};
Bias bias(bool ma1, bool correct, Score which, double F, double alpha) {
  const size_t n = 1500, seeds = 80;
  const double T = 0.001, sigma = 0.05;
  double sum = 0, sum2 = 0, mse_sum = 0;
  for (uint64_t seed = 1; seed <= seeds; ++seed) {
    qsmf::sim::Rng rng(seed * 7919);
    std::vector<double> truth(n), u(n);
    double prev = sigma * rng.normal();
    for (size_t k = 0; k < n; ++k) {
      truth[k] = std::sin(2 * M_PI * 1.5 * T * double(k));
      const double w = sigma * rng.normal();
      u[k] = truth[k] + (ma1 ? w - prev : w);
      prev = w;
    }
    NoiseEstimate noise;  // the true covariances: this tests the estimate, not the estimator
    noise.gamma0 = ma1 ? 2 * sigma * sigma : sigma * sigma;
    noise.gamma1 = ma1 ? -sigma * sigma : 0.0;
    const std::vector<SampleClass> kept(n, SampleClass::kept), masked(n, SampleClass::impulse);
    const Candidate c{F, alpha, false};
    CandidateSums est, tru;
    score_candidates({u, T, kept, truth, 150, n}, {&c, 1}, {&est, 1});
    score_candidates({u, T, masked, truth, 150, n}, {&c, 1}, {&tru, 1});  // (x1 - truth)^2
    const double mse = tru.off / double(tru.masked);
    const double s = which == Score::sure ? sure_score(est, noise, correct)
                                          : prediction_score(est, noise, correct);
    sum += s - mse;
    sum2 += (s - mse) * (s - mse);
    mse_sum += mse;
  }
  Bias b;
  b.mean_diff = sum / double(seeds);
  const double sd = std::sqrt(std::max(0.0, sum2 / double(seeds) - b.mean_diff * b.mean_diff));
  b.z = b.mean_diff / (sd / std::sqrt(double(seeds)));
  b.mean_mse = mse_sum / double(seeds);
  return b;
}

TEST(Sure, IsUnbiasedForWhiteGaussianNoise) {
  for (const auto& [F, alpha] :
       {std::pair{30.0, 1.0}, std::pair{300.0, 1.5}, std::pair{3000.0, 4.0}}) {
    const Bias b = bias(false, false, Score::sure, F, alpha);
    EXPECT_LT(std::fabs(b.z), 3.5)
        << "F " << F << " alpha " << alpha << " mean diff " << b.mean_diff << " mse " << b.mean_mse;
    EXPECT_LT(std::fabs(b.mean_diff), 0.03 * b.mean_mse) << "F " << F;
  }
}

TEST(Sure, NeedsTheLag1CorrectionForDifferencedNoise) {
  for (const auto& [F, alpha] :
       {std::pair{300.0, 1.5}, std::pair{3000.0, 4.0}, std::pair{30000.0, 2.0}}) {
    const Bias fixed = bias(true, true, Score::sure, F, alpha);
    EXPECT_LT(std::fabs(fixed.z), 3.5)
        << "F " << F << " mean diff " << fixed.mean_diff << " mse " << fixed.mean_mse;
    EXPECT_LT(std::fabs(fixed.mean_diff), 0.03 * fixed.mean_mse) << "F " << F;
    // Without it the estimate is off, the more the more the filter follows the input.
    const Bias naive = bias(true, false, Score::sure, F, alpha);
    if (F >= 3000) {
      EXPECT_GT(std::fabs(naive.z), 10) << "F " << F << " mean diff " << naive.mean_diff;
    }
  }
}

TEST(Prediction, IsBiasedTowardsTheTruthPlusALagItDoesNotSee) {
  // The one-step prediction error minus the noise variance estimates the prediction's error,
  // not the filter's: at a large F it overstates the MSE (the filter's last step towards u(k)
  // is not in it). This is the bias docs/tuning.md measures against SURE.
  const Bias b = bias(false, false, Score::prediction, 3000.0, 4.0);
  EXPECT_GT(b.z, 4) << "mean diff " << b.mean_diff << " mse " << b.mean_mse;
}

TEST(FilterInput, HoldsOnlySentinelsWhenAsked) {
  EXPECT_TRUE(std::isnan(filter_input(0.0, SampleClass::sentinel, true)));
  EXPECT_EQ(filter_input(0.0, SampleClass::sentinel, false), 0.0);
  EXPECT_EQ(filter_input(7.0, SampleClass::impulse, true), 7.0);
}

}  // namespace
