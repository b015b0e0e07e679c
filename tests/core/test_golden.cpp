// qsmf::Filter<double> and Filter<float> against the golden vectors of the independent Python
// reference (reference/qsmf_reference.py: algorithm (21)/(22) evaluated as the paper writes it).
//
// Tolerance. The C++ step is (21) multiplied through by T, so its roundings differ from the
// paper's. Each step of either is within a few roundings of the exact step, and the filter does
// not amplify errors (the sliding surface attracts), but while it coasts on the bang-bang arcs the
// per-step roundings add up (x1 sums thousands of increments), so the difference is a multiple
// of the rounding unit of the signal that grows with the length of a transient. With S = the
// largest |u| or |x1| of the run and eps the machine epsilon, every sample must satisfy
//   |x1 - x1_ref| <= K1 * eps * S            |x2 - x2_ref| <= K2 * eps * S / T
// (x2 is a difference of two x1 values divided by T, so its rounding unit is eps*S/T).
// Measured maxima over all cases (each test prints its own):
//   double: K1 31.9 (step_large_negative: 5000 samples of coasting), 19.1 params_fast, <= 3.5
//           elsewhere; K2 0.30.
//   float:  K1 90.1 (ultrasonic_like), 53.2 step_large_negative, 29.6 params_fast, <= 9.5
//           elsewhere; K2 11.4 (ultrasonic).
//           The float filter's parameters and inputs are also rounded to float.
// Bounds, about twice the measured maxima:
constexpr double kDoubleK1 = 128.0, kDoubleK2 = 1.0;
constexpr double kFloatK1 = 192.0, kFloatK2 = 24.0;
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "golden_vectors.hpp"
#include "qsmf/qsmf.hpp"

namespace {

using qsmf::test::GoldenCase;

enum class Mode { step_u, step_u_T, step_u_dt };

struct Worst {
  double x1 = 0, x2 = 0;  // in units of eps*S and eps*S/T
  size_t at = 0;
};

double scale_of(const GoldenCase& c) {
  double s = std::max(std::fabs(c.x1_0), 1e-300);
  for (const auto& r : c.rows) s = std::max({s, std::fabs(r.u), std::fabs(r.x1)});
  return s;
}

double min_dt(const GoldenCase& c) {
  double m = c.T;
  for (const auto& r : c.rows) m = std::min(m, r.dt);
  return m;
}

template <class R> Worst run_case(const GoldenCase& c, Mode mode, double K1, double K2) {
  const qsmf::Params<R> p{R(c.F), R(c.alpha), R(c.T)};
  EXPECT_EQ(qsmf::check(p), qsmf::Status::ok);
  qsmf::Filter<R> f{p};
  f.reset(R(c.x1_0), R(c.x2_0));
  const double eps = double(std::numeric_limits<R>::epsilon());
  const double S = scale_of(c);
  const double tol1 = K1 * eps * S;
  const double tol2 = K2 * eps * S / min_dt(c);
  Worst w;
  for (size_t k = 0; k < c.rows.size(); ++k) {
    const auto& r = c.rows[k];
    const R y = mode == Mode::step_u     ? f.step(R(r.u))
                : mode == Mode::step_u_T ? f.step(R(r.u), p.T)
                                         : f.step(R(r.u), R(r.dt));
    EXPECT_EQ(y, f.value());
    const double e1 = std::fabs(double(f.value()) - r.x1);
    const double e2 = std::fabs(double(f.derivative()) - r.x2);
    if (e1 / (eps * S) > w.x1) {
      w.x1 = e1 / (eps * S);
      w.at = k;
    }
    w.x2 = std::max(w.x2, e2 / (eps * S / min_dt(c)));
    if (e1 > tol1 || e2 > tol2) {
      ADD_FAILURE() << c.name << " sample " << k + 1 << " (u=" << r.u
                    << "): x1=" << double(f.value()) << " ref " << r.x1 << " (err " << e1
                    << ", tol " << tol1 << "), x2=" << double(f.derivative()) << " ref " << r.x2
                    << " (err " << e2 << ", tol " << tol2 << ")";
      return w;
    }
  }
  EXPECT_EQ(f.rejected(), 0u);
  return w;
}

class Golden : public ::testing::TestWithParam<std::string> {};

template <class R>
void check_all_modes(const GoldenCase& c, double K1, double K2, const char* type) {
  if (c.variable_dt) {
    const Worst w = run_case<R>(c, Mode::step_u_dt, K1, K2);
    std::printf("[golden] %s %-20s step(u,dt): max |dx1| = %.2f eps*S, max |dx2| = %.2f eps*S/dt\n",
                type, c.name.c_str(), w.x1, w.x2);
  } else {
    const Worst a = run_case<R>(c, Mode::step_u, K1, K2);
    const Worst b = run_case<R>(c, Mode::step_u_T, K1, K2);
    std::printf(
        "[golden] %s %-20s step(u): max |dx1| = %.2f eps*S, max |dx2| = %.2f eps*S/T"
        " (step(u,T): %.2f, %.2f)\n",
        type, c.name.c_str(), a.x1, a.x2, b.x1, b.x2);
  }
}

TEST_P(Golden, DoubleMatchesPaperAlgorithm) {
  const GoldenCase c = qsmf::test::read_golden(qsmf::test::golden_dir(), GetParam());
  check_all_modes<double>(c, kDoubleK1, kDoubleK2, "double");
}

TEST_P(Golden, FloatMatchesPaperAlgorithm) {
  const GoldenCase c = qsmf::test::read_golden(qsmf::test::golden_dir(), GetParam());
  check_all_modes<float>(c, kFloatK1, kFloatK2, "float ");
}

INSTANTIATE_TEST_SUITE_P(AllCases, Golden, ::testing::ValuesIn(qsmf::test::golden_case_names()),
                         [](const auto& case_info) { return case_info.param; });

// The settled part of a clean step is exact in double: the golden file ends at (u, 0) exactly and
// so must the filter (the property test checks it without the reference too).
TEST(GoldenStep, DoubleEndsExactlyAtTarget) {
  const GoldenCase c = qsmf::test::read_golden(qsmf::test::golden_dir(), "step_from_rest");
  qsmf::Filter<double> f{{c.F, c.alpha, c.T}};
  for (const auto& r : c.rows) f.step(r.u);
  EXPECT_EQ(c.rows.back().x1, 1.0);
  EXPECT_EQ(c.rows.back().x2, 0.0);
  EXPECT_EQ(f.value(), 1.0);
  EXPECT_EQ(f.derivative(), 0.0);
}

}  // namespace
