// Metrics on hand-computable cases and against numpy (reference/metrics_reference.py).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include "qsmf/sim/metrics.hpp"
#include "qsmf/sim/text.hpp"

using namespace qsmf::sim;

TEST(Metrics, RmseAndMaxErrorByHand) {
  const std::vector<double> a{1, 2, 3, 4}, b{1, 0, 3, 8};
  EXPECT_DOUBLE_EQ(rmse(a, b, 0), std::sqrt((4.0 + 16.0) / 4.0));
  EXPECT_DOUBLE_EQ(rmse(a, b, 2), std::sqrt(16.0 / 2.0));
  EXPECT_DOUBLE_EQ(max_abs_diff(a, b, 0), 4.0);
}

TEST(Metrics, LagOfAnExactIntegerShift) {
  std::vector<double> x(1000), y(1000);
  for (size_t k = 0; k < x.size(); ++k) x[k] = std::sin(double(k) * 0.05);
  for (size_t k = 0; k < y.size(); ++k) y[k] = k >= 12 ? x[k - 12] : 0.0;
  // The integer minimum is exact (zero error); the parabola's vertex moves it by well under a
  // thousandth of a sample because the neighbours' errors are not quite symmetric.
  EXPECT_NEAR(best_lag(y, x, 100, 40), 12.0, 1e-3);
  EXPECT_NEAR(best_lag(x, y, 100, 40), -12.0, 1e-3);
}

TEST(Metrics, RestWindowsOvershootChatterAndSettling) {
  MetricWindows w;
  w.T = 0.1;
  w.min_rest = 0.3;
  w.settle_band = 0.05;
  // Truth: 0 for 5 samples, then 1 for 10. Output: rises, overshoots to 1.2, then alternates.
  const std::vector<double> truth{0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  const std::vector<double> y{0, 0, 0, 0, 0, 0.5, 1.2, 1.1, 1.0, 1.01, 1.0, 1.01, 1.0, 1.01, 1.0};
  const auto r = rest_windows(truth, w);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].begin, 5u);
  EXPECT_EQ(r[1].prev_level, 0.0);
  const Metrics m =
      score(y, std::vector<double>(y.size(), 0.0), truth, std::vector<double>(y.size(), 0.0), w);
  EXPECT_NEAR(m.overshoot, 0.2, 1e-12);
  // Settling: last sample outside 1 +- 0.05 is k = 7 (1.1); the approach began at k = 5
  // (end of the first rest window), so it settles 3 samples later.
  EXPECT_NEAR(m.settling, 0.3, 1e-12);
  // Second halves: window 1 k = 2..4 (flat); window 2 k = 10..14: dy = +.01 -.01 +.01 -.01 from
  // k = 11 on: 3 sign changes over 4 samples (0.4 s); window 1 adds 2 flat samples (0.2 s).
  EXPECT_NEAR(m.chatter, 3.0 / 0.6, 1e-9);
  EXPECT_NEAR(m.tv_rest, 0.04 / 0.6, 1e-9);
}

TEST(Metrics, ChatterIgnoresExactlyConstantOutputs) {
  MetricWindows w;
  w.T = 0.001;
  const std::vector<double> truth(2000, 3.0), y(2000, 3.0);
  const Metrics m = score(y, y, truth, truth, w);
  EXPECT_EQ(m.chatter, 0.0);
  EXPECT_EQ(m.tv_rest, 0.0);
  EXPECT_EQ(m.rmse, 0.0);
}

TEST(Metrics, RoughnessIsTheRmsSecondDifference) {
  const std::vector<double> y{0, 1, 4, 9, 16};  // second difference 2 everywhere
  EXPECT_DOUBLE_EQ(roughness(y, 0), 2.0);
}

TEST(Metrics, AgreeWithNumpy) {
  // The same closed-form cases as metrics_reference.py.
  const size_t N = 4000, FROM = 500;
  const long MAXLAG = 60;
  auto xs = [](double t) {
    return std::sin(2 * std::numbers::pi * t / 400.0) +
           0.3 * std::sin(2 * std::numbers::pi * t / 97.0);
  };
  std::vector<double> x(N);
  for (size_t k = 0; k < N; ++k) x[k] = xs(double(k));
  auto make = [&](const std::string& name) {
    std::vector<double> y(N);
    for (size_t k = 0; k < N; ++k) {
      const double t = double(k);
      if (name == "delay7.4")
        y[k] = xs(t - 7.4) + 0.01 * std::cos(2 * std::numbers::pi * t / 13.0);
      else if (name == "delay0")
        y[k] = x[k] + 0.05 * std::sin(2 * std::numbers::pi * t / 7.0);
      else if (name == "advance3")
        y[k] = xs(t + 3.0);
      else
        y[k] = 0.8 * xs(t - 25.0) + 0.1;
    }
    return y;
  };
  std::ifstream f(QSMF_SIM_GOLDEN "/metrics.csv");
  ASSERT_TRUE(f);
  std::string line;
  std::getline(f, line);
  int n = 0;
  while (std::getline(f, line)) {
    const auto c = split(line, ",");
    const auto y = make(c[0]);
    EXPECT_NEAR(rmse(y, x, FROM), std::stod(c[1]), 1e-12) << c[0];
    EXPECT_NEAR(max_abs_diff(y, x, FROM), std::stod(c[2]), 1e-12) << c[0];
    EXPECT_NEAR(best_lag(y, x, FROM, MAXLAG), std::stod(c[3]), 1e-9) << c[0];
    ++n;
  }
  EXPECT_EQ(n, 4);
}
