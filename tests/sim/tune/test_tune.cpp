// qsmf::tune end to end: what it refuses, what it counts and warns about, and that its choice
// is good where the truth is known (the full comparison is the tune.validation test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "qsmf/sim/rng.hpp"
#include "qsmf/tune/score.hpp"
#include "qsmf/tune/tune.hpp"

namespace {

using namespace qsmf::tune;

std::vector<double> sine_noise(size_t n, double sigma, uint64_t seed,
                               std::vector<double>* truth = nullptr) {
  qsmf::sim::Rng rng(seed);
  std::vector<double> u(n);
  for (size_t k = 0; k < n; ++k) {
    const double t = 20 + 10 * std::sin(2 * M_PI * 0.5e-3 * double(k));
    if (truth) truth->push_back(t);
    u[k] = t + sigma * rng.normal();
  }
  return u;
}

bool has_warning(const Result& r, const std::string& part) {
  for (const auto& w : r.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

std::string error_of(std::span<const double> u, double T, const Options& o = {}) {
  try {
    tune(u, T, o);
  } catch (const Error& e) { return e.what(); }
  return "";
}

TEST(Tune, RefusesWhatItCannotWorkWith) {
  const std::vector<double> u = sine_noise(2000, 0.05, 1);
  EXPECT_NE(error_of(u, 0.0).find("T must be finite and > 0"), std::string::npos);
  EXPECT_NE(error_of(u, -1).find("T must"), std::string::npos);
  EXPECT_NE(error_of(u, std::nan("")).find("T must"), std::string::npos);
  EXPECT_NE(error_of(u, std::numeric_limits<double>::infinity()).find("T must"), std::string::npos);
  // Below the floor it says how much more to record, in seconds at the recording's rate.
  const std::string few = error_of(std::vector<double>(u.begin(), u.begin() + 40), 0.01);
  EXPECT_NE(few.find("too few samples: 40 finite (0.4 s at T = 0.01 s)"), std::string::npos) << few;
  EXPECT_NE(few.find("record at least 0.1 s more"), std::string::npos) << few;
  std::vector<double> nans(u);
  for (size_t k = 0; k < nans.size(); k += 2) nans[k] = std::nan("");
  for (size_t k = 1; k < 1920; k += 2) nans[k] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(nans, 0.001).find("too few samples: 40 finite"), std::string::npos);
  Options o;
  o.sentinels = {0};
  EXPECT_NE(error_of(std::vector<double>(1000, 0.0), 0.001, o).find("every sample is masked"),
            std::string::npos);
  o.sentinels.clear();
  o.alphas = {0.5};
  EXPECT_NE(error_of(u, 0.001, o).find("alpha"), std::string::npos);
  o.alphas = {1, 2};
  o.range = Range{5, 1};
  EXPECT_NE(error_of(u, 0.001, o).find("range"), std::string::npos);
}

TEST(Tune, ChoosesOnAShortRecordingWithAWarningInSeconds) {
  // 110 samples of an HC-SR04 at 10 ms (issue 20): a choice, and how much more to record.
  const std::vector<double> u = sine_noise(110, 0.3, 2);
  for (Objective ob : {Objective::value, Objective::derivative, Objective::both}) {
    Options o;
    o.objective = ob;
    const Result r = tune(u, 0.01, o);
    EXPECT_GT(r.F, 0);
    EXPECT_TRUE(has_warning(r, "short recording: 110 samples (1.1 s at T = 0.01 s)"));
    EXPECT_TRUE(has_warning(r, "s more of the motion the filter must follow"));
  }
}

TEST(Tune, CountsNonFiniteSamplesAndTunesAroundThem) {
  std::vector<double> truth;
  std::vector<double> u = sine_noise(6000, 0.05, 2, &truth);
  for (size_t k = 500; k < u.size(); k += 101) u[k] = std::nan("");
  u[3000] = -std::numeric_limits<double>::infinity();
  const Result r = tune(u, 0.001);
  EXPECT_EQ(r.diag.nonfinite, 56u);
  EXPECT_EQ(r.diag.samples, 6000u);
  EXPECT_GT(r.F, 0);
  EXPECT_TRUE(std::isfinite(r.diag.expected_rmse));
}

TEST(Tune, ChoosesWellAndEstimatesItsOwnError) {
  std::vector<double> truth;
  const std::vector<double> u = sine_noise(8000, 0.05, 3, &truth);
  const Result r = tune(u, 0.001);
  const std::vector<SampleClass> cls(u.size(), SampleClass::kept);
  auto rmse = [&](double F, double alpha) {
    const std::vector<double> y = run_filter(u, cls, 0.001, {F, alpha, false});
    double mse = 0;
    for (size_t k = 800; k < u.size(); ++k)
      mse += (y[k] - truth[k]) * (y[k] - truth[k]) / double(u.size() - 800);
    return std::sqrt(mse);
  };
  double best = std::numeric_limits<
      double>::infinity();  // the best that the truth allows, on a grid of 1/24 decade
  for (double e = 0; e < 6; e += 1.0 / 24)
    for (double a : {1.0, 1.5, 2.0, 3.0, 4.0}) best = std::fmin(best, rmse(std::pow(10.0, e), a));
  const double got = rmse(r.F, r.alpha);
  EXPECT_LT(got, 1.05 * best);
  EXPECT_LT(got, 0.8 * 0.05);  // better than the raw input's 0.05
  // Its own estimate of the error is close to the truth's.
  EXPECT_NEAR(r.diag.expected_rmse / got, 1.0, 0.15);
  EXPECT_NEAR(r.diag.noise_sigma, 0.05, 0.003);
  EXPECT_FALSE(r.diag.noise_correlated);
  EXPECT_TRUE(r.diag.residual_white);
  EXPECT_GE(r.F, r.diag.F_min);
  EXPECT_LE(r.F, r.diag.F_max);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  // Deterministic.
  const Result again = tune(u, 0.001);
  EXPECT_EQ(again.F, r.F);
  EXPECT_EQ(again.alpha, r.alpha);
}

TEST(Tune, HoldsDropoutSentinelsAndSaysWhy) {
  std::vector<double> truth;
  std::vector<double> u = sine_noise(8000, 0.05, 4, &truth);
  qsmf::sim::Rng rng(40);
  for (size_t k = 100; k < u.size();)
    if (rng.bernoulli(0.02))
      for (uint64_t j = 1 + rng.below(5); j > 0 && k < u.size(); --j) u[k++] = 0.0;
    else
      ++k;
  Options o;
  o.sentinels = {0};
  const Result r = tune(u, 0.001, o);
  EXPECT_TRUE(r.sentinels_given);
  EXPECT_TRUE(r.hold_sentinels);
  EXPECT_LT(r.diag.expected_rmse_held, r.diag.expected_rmse_raw);
  EXPECT_GT(r.diag.sentinel, 300u);
  EXPECT_NEAR(r.diag.sentinel_fraction, double(r.diag.sentinel) / 8000.0, 1e-12);
  EXPECT_GE(r.diag.longest_burst, 5u);
  // No sentinel occurs: nothing to hold, and it says so.
  const Result none = tune(sine_noise(4000, 0.05, 5), 0.001, o);
  EXPECT_FALSE(none.hold_sentinels);
  EXPECT_TRUE(has_warning(none, "no sample equals a sentinel"));
}

TEST(Tune, CorrectsAndReportsDifferencedNoise) {
  qsmf::sim::Rng rng(6);
  std::vector<double> u(6000);
  double prev = 0;
  for (size_t k = 0; k < u.size(); ++k) {
    const double w = 2 * rng.normal();
    u[k] = 100 * std::sin(2 * M_PI * 0.4e-3 * double(k)) + w - prev;
    prev = w;
  }
  const Result r = tune(u, 0.001);
  EXPECT_TRUE(r.diag.noise_correlated);
  EXPECT_NEAR(r.diag.noise_rho1, -0.5, 0.05);
  EXPECT_TRUE(r.diag.residual_white);  // lag 1 is corrected, lags 2 and 3 are white
  EXPECT_TRUE(has_warning(r, "correlated at lag 1"));
}

// A recording of steps (steps-spikes' kind): the objective derivative takes its 4 jumps as steps
// (steps.hpp) and says so; the noise it describes without them is white, as it was made. A sine
// of the same noise has none.
TEST(Tune, TakesJumpsAsStepsForTheDerivative) {
  qsmf::sim::Rng rng(9);
  std::vector<double> u;
  for (double level : {0.0, 0.8, -0.4, 0.5, 1.6})
    for (int i = 0; i < 700; ++i) u.push_back(level + 0.01 * rng.normal());
  Options o;
  o.objective = Objective::derivative;
  const Result r = tune(u, 0.001, o);
  EXPECT_EQ(r.diag.steps, 4u);
  EXPECT_TRUE(has_warning(r, "jumps 4 times"));
  EXPECT_FALSE(r.diag.noise_correlated) << "rho1 " << r.diag.noise_rho1;
  EXPECT_LT(std::fabs(r.diag.noise_rho1), 0.1);
  EXPECT_NEAR(r.diag.noise_sigma, 0.01, 0.002);
  // Read as motion (Options::find_steps false), each jump J is J/T in x2's reference: its
  // expected error is far larger.
  Options as_motion = o;
  as_motion.find_steps = false;
  const Result m = tune(u, 0.001, as_motion);
  EXPECT_EQ(m.diag.steps, 0u);
  EXPECT_GT(m.diag.expected_rmse_x2, 10 * r.diag.expected_rmse_x2)
      << m.diag.expected_rmse_x2 << " " << r.diag.expected_rmse_x2;
  const Result v = tune(u, 0.001);  // the value's score does not read x2's reference
  EXPECT_FALSE(has_warning(v, "jumps"));
  const Result smooth = tune(sine_noise(6000, 0.01, 3), 0.001, o);
  EXPECT_EQ(smooth.diag.steps, 0u);
  EXPECT_FALSE(has_warning(smooth, "jumps"));
}

TEST(Tune, WarnsWhereTheRecordingCannotSupportAChoice) {
  // Short.
  EXPECT_TRUE(has_warning(tune(sine_noise(600, 0.05, 7), 0.001), "short recording"));
  // Never moves: a constant level under noise.
  qsmf::sim::Rng rng(8);
  std::vector<double> flat(4000);
  for (double& x : flat) x = 5 + 0.1 * rng.normal();
  EXPECT_TRUE(has_warning(tune(flat, 0.001), "hardly moves"));
  // Quantised to a few levels.
  std::vector<double> q = sine_noise(4000, 0.3, 9);
  for (double& x : q) x = std::round(x / 4) * 4;
  EXPECT_TRUE(has_warning(tune(q, 0.001), "distinct values"));
  // Low-pass filtered noise: correlated beyond lag 1.
  std::vector<double> ar = sine_noise(6000, 0.0, 10);
  double a = 0;
  for (double& x : ar) {
    a = 0.7 * a + 0.05 * rng.normal();
    x += a;
  }
  const Result rar = tune(ar, 0.001);
  EXPECT_FALSE(rar.diag.residual_white);
  EXPECT_TRUE(has_warning(rar, "beyond lag 1"));
}

// searched_F_range (qsmf-filter --F auto's range): the range tune() searches, exactly, without the
// search; and that range is what tune.hpp's step 4 says: c = F T^2 from R / N^2 to R, with R
// the signal's 1st-to-99th percentile spread (here, with no impulse, of every sample).
TEST(Tune, SearchedFRangeIsTheRangeTuneSearches) {
  for (const uint64_t seed : {3u, 4u}) {
    const std::vector<double> u = sine_noise(4000, 0.05, seed);
    const double T = 0.001;
    const FRange r = searched_F_range(u, T);
    const Result full = tune(u, T);
    EXPECT_EQ(r.F_min, full.diag.F_min);
    EXPECT_EQ(r.F_max, full.diag.F_max);
    EXPECT_NEAR(r.F_max / r.F_min, 4000.0 * 4000.0, 1e-6 * 4000.0 * 4000.0);
    std::vector<double> s = u;
    std::sort(s.begin(), s.end());
    const double R =
        s[size_t(0.99 * double(s.size() - 1))] - s[size_t(0.01 * double(s.size() - 1))];
    EXPECT_NEAR(r.F_max * T * T, R, 0.01 * R);
  }
  const std::vector<double> few(10, 1.0);
  EXPECT_THROW(searched_F_range(few, 0.001), Error);
}

}  // namespace
