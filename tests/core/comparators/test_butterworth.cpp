// Butterworth<R> and Butterworth<Q>: against scipy (butter + lfilter) and a Python integer model,
// and the properties a 2nd-order Butterworth low-pass must have.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "carry_over.hpp"
#include "golden.hpp"
#include "qsmf/comparators/butterworth.hpp"
#include "qsmf/comparators/butterworth_fixed.hpp"

namespace {

using qsmf::Butterworth;
using qsmf::ButterworthParams;
using qsmf::Status;
using qsmf::test::load_golden;
using qsmf::test::max_abs;

constexpr int kFloatCases = 6;
constexpr int kFixedCases = 7;

static_assert(std::is_trivially_copyable_v<Butterworth<float>>);
static_assert(std::is_trivially_copyable_v<Butterworth<qsmf::q16_16>>);

// Compile-time design: firmware builds the fixed filter as a constant, no double at run time.
constexpr Butterworth<qsmf::q16_16> kConstFixed{{10.0, 0.001}};
static_assert(kConstFixed.status() == Status::ok);
static_assert(kConstFixed.coeffs().b0 > 0);

// Max |y - column col| over the case, and the input's scale.
template <class R>
double run_max_error(const qsmf::test::Golden& g, std::size_t col, double* scale) {
  Butterworth<R> f{ButterworthParams<R>{R(g.params[0]), R(g.params[1])}};
  EXPECT_EQ(f.status(), Status::ok);
  double err = 0.0;
  for (const auto& r : g.rows) {
    const double y = double(f.step(R(r[0])));
    err = std::fmax(err, std::fabs(y - r.at(col)));
  }
  *scale = max_abs(g.column(0));
  return err;
}

TEST(Butterworth, CoefficientsMatchScipyButter) {
  for (int i = 0; i < kFloatCases; ++i) {
    const auto g = load_golden("butterworth_" + std::to_string(i) + ".txt");
    const Butterworth<double> f{{g.params[0], g.params[1]}};
    const auto& c = f.coeffs();
    const double want[5] = {g.params[2], g.params[3], g.params[4], g.params[5], g.params[6]};
    const double have[5] = {c.b0, c.b1, c.b2, c.a1, c.a2};
    // a1, a2 to rounding; b0 = (1 + a1 + a2)/4 is taken from the stored a1, a2 (DC gain 1), so
    // it carries their rounding divided by 4 b0.
    const double tol_b = 1e-15 / (4.0 * want[0]);
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR(have[j], want[j], (j < 3 ? tol_b : 1e-15) * std::fabs(want[j]))
          << "case " << i << " (fc " << g.params[0] << " Hz, T " << g.params[1] << ") coefficient "
          << j;
  }
}

TEST(Butterworth, DoubleMatchesScipyLfilter) {
  for (int i = 0; i < kFloatCases; ++i) {
    const auto g = load_golden("butterworth_" + std::to_string(i) + ".txt");
    double scale = 0;
    const double err = run_max_error<double>(g, 1, &scale);
    EXPECT_LE(err, 1e-11 * scale) << "case " << i << " fc " << g.params[0] << " T " << g.params[1];
    std::printf("butterworth double case %d: max |y - scipy| = %.3g (input scale %.3g)\n", i, err,
                scale);
  }
}

TEST(Butterworth, FloatMatchesScipyLfilter) {
  for (int i = 0; i < kFloatCases; ++i) {
    const auto g = load_golden("butterworth_" + std::to_string(i) + ".txt");
    double scale = 0;
    const double err = run_max_error<float>(g, 2, &scale);
    std::printf("butterworth float case %d: max |y - scipy| = %.3g (input scale %.3g)\n", i, err,
                scale);
    // The float state rounding (2^-24 of the signal per step) is amplified by up to the DC gain
    // of 1/A(z), 1/(4 b0): large at a low cutoff, which is why fc*T < 1e-3 wants double or fixed.
    const double b0 = g.params[2];
    const double bound = scale * 0x1p-24 * (8.0 + 1.0 / (4.0 * b0));
    EXPECT_LE(err, bound) << "case " << i << " fc " << g.params[0] << " T " << g.params[1];
  }
}

template <class Qt> void check_fixed_case(const qsmf::test::Golden& g, int i) {
  const Butterworth<Qt> f0{{g.params[0], g.params[1]}};
  ASSERT_EQ(f0.status(), Status::ok) << qsmf::to_string(f0.status());
  const auto& c = f0.coeffs();
  // Coefficients quantized from our own design equal those quantized from scipy's.
  EXPECT_EQ(c.b0, int32_t(g.params[5])) << "case " << i;
  EXPECT_EQ(c.b1, int32_t(g.params[6])) << "case " << i;
  EXPECT_EQ(c.b2, int32_t(g.params[7])) << "case " << i;
  EXPECT_EQ(c.a1, int32_t(g.params[8])) << "case " << i;
  EXPECT_EQ(c.a2, int32_t(g.params[9])) << "case " << i;
  Butterworth<Qt> f = f0;
  std::size_t k = 0;
  int mismatches = 0;
  for (const auto& r : g.rows) {
    const auto y = f.step(Qt::from_raw(typename Qt::raw_type(r[0])));
    const auto want = int64_t(r[1]);
    if (int64_t(y.raw) != want && ++mismatches <= 5)
      ADD_FAILURE() << "case " << i << " sample " << k << ": raw 0x" << std::hex << y.raw
                    << " want 0x" << want << std::dec;
    ++k;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(f.saturated(), uint32_t(g.params[4])) << "case " << i;
}

TEST(ButterworthFixed, BitExactAgainstPythonIntegerModel) {
  for (int i = 0; i < kFixedCases; ++i) {
    const auto g = load_golden("butterworth_fixed_" + std::to_string(i) + ".txt");
    const int frac = int(g.params[2]);
    const int bits = int(g.params[3]);
    if (bits == 32 && frac == 16) {
      check_fixed_case<qsmf::q16_16>(g, i);
    } else if (bits == 16 && frac == 12) {
      check_fixed_case<qsmf::Q<int16_t, 12>>(g, i);
    } else {
      FAIL() << "golden case " << i << " uses a format the test does not know: Q" << bits << "."
             << frac;
    }
  }
}

// Sum of |h| for the impulse response h of 1 / A(z), A from the Q3.29 coefficients.
double inverse_a_l1(const qsmf::BiquadCoeffs<int32_t>& c, double fc, double T) {
  const double a1 = std::ldexp(double(c.a1), -29);
  const double a2 = std::ldexp(double(c.a2), -29);
  double v1 = 0, v2 = 0, sum = 0;
  const int n = int(200.0 / (fc * T)) + 1000;
  for (int k = 0; k < n; ++k) {
    const double v = (k == 0 ? 1.0 : 0.0) - a1 * v1 - a2 * v2;
    sum += std::fabs(v);
    v2 = v1;
    v1 = v;
  }
  return sum;
}

// With full error feedback the accumulator follows the unquantized recursion of the Q3.29
// coefficients except for the floor of the feedback term (< 2^-29 LSB per step, through 1/A),
// and the output is its rounding: |y - y_unquantized| <= 1/2 + 2^-29 sum|h_{1/A}| LSB. Checked
// against the same coefficients run unquantized (double, in the golden file; 1e-4 LSB allows
// for its own rounding); the distance to the exact double design is printed for the README.
template <class Qt> void check_error_bound(const qsmf::test::Golden& g, int i) {
  const double lsb = std::ldexp(1.0, -Qt::frac_bits);
  Butterworth<Qt> f{{g.params[0], g.params[1]}};
  Butterworth<double> d{{g.params[0], g.params[1]}};
  const double bound =
      0.5 + std::ldexp(inverse_a_l1(f.coeffs(), g.params[0], g.params[1]), -29) + 1e-4;
  double worst = 0, worst_design = 0;
  for (const auto& r : g.rows) {
    const double y = double(f.step(Qt::from_raw(typename Qt::raw_type(r[0]))).raw);
    worst = std::fmax(worst, std::fabs(y - r[2]));
    worst_design = std::fmax(worst_design, std::fabs(y * lsb - d.step(r[0] * lsb)) / lsb);
  }
  std::printf(
      "butterworth fixed case %d (fc %g Hz, Q.%d): |y - same coeffs unquantized| <= %.4f LSB "
      "(bound %.4f); |y - double design| <= %.3f LSB\n",
      i, g.params[0], Qt::frac_bits, worst, bound, worst_design);
  EXPECT_LE(worst, bound) << "case " << i;
}

TEST(ButterworthFixed, OutputIsTheUnquantizedResponseRounded) {
  int checked = 0;
  for (int i = 0; i < kFixedCases; ++i) {
    const auto g = load_golden("butterworth_fixed_" + std::to_string(i) + ".txt");
    if (g.params[4] != 0.0) continue;  // saturating cases: checked bit-exactly above
    ++checked;
    if (int(g.params[2]) == 16) {
      check_error_bound<qsmf::q16_16>(g, i);
    } else {
      check_error_bound<qsmf::Q<int16_t, 12>>(g, i);
    }
  }
  EXPECT_GE(checked, 4);
}

// Steady-state amplitude of a sine of frequency f through the filter, measured on the last
// whole periods after the transient.
template <class R> double sine_gain(double fc, double T, double f) {
  Butterworth<R> bw{ButterworthParams<R>{R(fc), R(T)}};
  const int n = int(30.0 / (f * T)) + int(20.0 / (fc * T));
  const int tail = int(5.0 / (f * T));
  double peak = 0;
  for (int k = 0; k < n; ++k) {
    const double u = std::sin(2.0 * M_PI * f * T * k);
    const double y = double(bw.step(R(u)));
    if (k >= n - tail) peak = std::fmax(peak, std::fabs(y));
  }
  return peak;
}

TEST(Butterworth, MinusThreeDecibelsAtTheCutoff) {
  const double cases[][2] = {{10.0, 1e-3}, {100.0, 1e-3}, {400.0, 1e-3}, {2.0, 1e-2}};
  for (const auto& c : cases) {
    // Sampling the sine's peak costs at most 1 - cos(pi f T) of amplitude.
    const double sampling = 1.0 - std::cos(M_PI * c[0] * c[1]);
    const double want = 1.0 / std::sqrt(2.0);
    EXPECT_NEAR(sine_gain<double>(c[0], c[1], c[0]), want, 1e-4 + sampling) << "fc " << c[0];
    EXPECT_NEAR(sine_gain<float>(c[0], c[1], c[0]), want, 1e-4 + sampling) << "fc " << c[0];
    // Two octaves above the cutoff a 2nd-order low-pass is down by about 12 dB more.
    if (4.0 * c[0] * c[1] < 0.5) {
      EXPECT_LT(sine_gain<double>(c[0], c[1], 4.0 * c[0]), 0.07) << "fc " << c[0];
    }
    // Well below the cutoff it passes.
    EXPECT_NEAR(sine_gain<double>(c[0], c[1], 0.05 * c[0]), 1.0, 1e-3) << "fc " << c[0];
  }
}

TEST(Butterworth, DcGainIsOne) {
  for (const double fc : {0.2, 1.0, 10.0, 100.0, 450.0}) {
    Butterworth<double> d{{fc, 1e-3}};
    Butterworth<float> f{{float(fc), 1e-3f}};
    Butterworth<qsmf::q16_16> q{{fc, 1e-3}};
    const auto u = qsmf::q16_16::from_double(1.25);
    const int n = int(60.0 / (fc * 1e-3)) + 20000;  // the slowest pole (fc 0.2 Hz) decays by 1e-45
    for (int k = 0; k < n; ++k) {
      d.step(1.25);
      f.step(1.25f);
      q.step(u);
    }
    // The increment form: once the input rests, the states decay to 0 and y = u + 0 exactly,
    // even in float at fc T = 2e-4 (where plain TDF-II ends up 5 % off).
    EXPECT_EQ(d.value(), 1.25) << "fc " << fc;
    EXPECT_EQ(f.value(), 1.25f) << "fc " << fc;
    // Integer DC gain is exactly 1 and the error feedback leaves no dead band.
    EXPECT_EQ(q.value().raw, u.raw) << "fc " << fc;
  }
}

TEST(Butterworth, ImpulseResponseDecays) {
  for (const double fc : {0.2, 1.0, 10.0, 250.0, 499.0}) {
    Butterworth<double> d{{fc, 1e-3}};
    double sum = d.step(1.0);
    const int n = 200000;  // near Nyquist the poles sit close to z = -1 and ring for long
    for (int k = 1; k < n; ++k) sum += d.step(0.0);
    EXPECT_LT(std::fabs(d.value()), 1e-12) << "fc " << fc;
    EXPECT_NEAR(sum, 1.0, 1e-9) << "fc " << fc;  // the impulse response sums to the DC gain
    // Poles inside the unit circle: the stability triangle of the stored coefficients.
    const auto& c = d.coeffs();
    EXPECT_LT(std::fabs(c.a2), 1.0);
    EXPECT_LT(std::fabs(c.a1), 1.0 + c.a2);
  }
}

TEST(Butterworth, ValidateTable) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Row {
    double fc, T;
    Status want;
  };
  const Row rows[] = {
      {10.0, 1e-3, Status::ok},          {499.9, 1e-3, Status::ok},
      {1e-3, 1e-3, Status::ok},          {10.0, 0.0, Status::bad_T},
      {10.0, -1e-3, Status::bad_T},      {10.0, nan, Status::bad_T},
      {10.0, inf, Status::bad_T},        {0.0, 1e-3, Status::bad_cutoff},
      {-1.0, 1e-3, Status::bad_cutoff},  {nan, 1e-3, Status::bad_cutoff},
      {inf, 1e-3, Status::bad_cutoff},   {500.0, 1e-3, Status::bad_cutoff},
      {600.0, 1e-3, Status::bad_cutoff}, {1e-300, 1e-300, Status::bad_cutoff},
  };
  for (const auto& r : rows) {
    EXPECT_EQ(qsmf::check(ButterworthParams<double>{r.fc, r.T}), r.want)
        << r.fc << " Hz, T " << r.T;
    EXPECT_NE(std::string(qsmf::to_string(r.want)), "unknown status");
  }
  // The same cutoff is fine in double, but float's rounded a1 = -2 puts a pole outside the unit
  // circle, and Q3.29 holds out a little longer.
  EXPECT_EQ(qsmf::check(ButterworthParams<double>{0.001, 1e-3}), Status::ok);
  EXPECT_EQ(qsmf::check(ButterworthParams<float>{0.001f, 1e-3f}), Status::unstable_coeffs);
  EXPECT_EQ(Butterworth<qsmf::q16_16>::check({0.001, 1e-3}), Status::unstable_coeffs);
  EXPECT_EQ(Butterworth<qsmf::q16_16>::check({0.1, 1e-3}), Status::ok);
  EXPECT_EQ(Butterworth<qsmf::q16_16>::check({10.0, 1e-10}), Status::fixed_overflow);
  EXPECT_EQ(Butterworth<qsmf::q16_16>::check({10.0, 0.0}), Status::bad_T);
  EXPECT_EQ(Butterworth<qsmf::q16_16>::check({600.0, 1e-3}), Status::bad_cutoff);
}

// Refused params give an inert filter (qsmf/status.hpp; until 0.1 a Butterworth passed its
// input through): it stays at 0 and says why. tests/core/test_setup_contract.cpp checks the same
// for every filter kind.
TEST(Butterworth, InvalidParamsGiveAnInertFilterAndSayWhy) {
  Butterworth<double> d{{600.0, 1e-3}};
  EXPECT_EQ(d.status(), Status::bad_cutoff);
  EXPECT_EQ(d.step(0.75), 0.0);
  EXPECT_EQ(d.rejected(), 0u);
  Butterworth<qsmf::q16_16> q{{10.0, -1.0}};
  EXPECT_EQ(q.status(), Status::bad_T);
  EXPECT_EQ(q.step(qsmf::q16_16::from_raw(12345)).raw, 0);
}

TEST(Butterworth, RejectsNonFiniteSamplesAndHolds) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Butterworth<double> clean{{10.0, 1e-3}};
  Butterworth<double> dirty{{10.0, 1e-3}};
  uint32_t refused = 0;
  for (int k = 0; k < 500; ++k) {
    const double u = std::sin(0.01 * k) + (k > 100 ? 1.0 : 0.0);
    if (k % 37 == 5) {
      const double bad = k % 3 == 0 ? nan : (k % 3 == 1 ? inf : -1e308);
      const double held = dirty.value();
      EXPECT_EQ(dirty.step(bad), held);
      ++refused;
      EXPECT_TRUE(std::isfinite(dirty.derivative()));
    }
    // The refused samples never entered the state: identical to a stream without them.
    ASSERT_EQ(dirty.step(u), clean.step(u)) << "sample " << k;
  }
  EXPECT_EQ(dirty.rejected(), refused);
  EXPECT_EQ(clean.rejected(), 0u);
}

TEST(Butterworth, StateCarriesOverASplitInput) {
  std::vector<double> ud;
  std::vector<float> uf;
  std::vector<qsmf::q16_16> uq;
  for (int k = 0; k < 1000; ++k) {
    const double u = (k > 300 ? 2.0 : 0.0) + 0.3 * std::sin(0.05 * k);
    ud.push_back(u);
    uf.push_back(float(u));
    uq.push_back(qsmf::q16_16::from_double(u));
  }
  qsmf::test::expect_split_equals_whole(Butterworth<double>{{10.0, 1e-3}}, ud, 417);
  qsmf::test::expect_split_equals_whole(Butterworth<float>{{10.0f, 1e-3f}}, uf, 417);
  qsmf::test::expect_split_equals_whole(Butterworth<qsmf::q16_16>{{10.0, 1e-3}}, uq, 417);
}

TEST(Butterworth, ResetSetsValueAndDerivative) {
  Butterworth<double> d{{10.0, 1e-3}};
  d.reset(3.0, 0.5);
  EXPECT_EQ(d.value(), 3.0);
  EXPECT_NEAR(d.derivative(), 0.5, 1e-9);
  d.reset(-2.5);  // steady state: a constant input comes out unchanged
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(d.step(-2.5), -2.5, 1e-14);
  EXPECT_EQ(d.derivative(), 0.0);

  Butterworth<qsmf::q16_16> q{{10.0, 1e-3}};
  const auto u0 = qsmf::q16_16::from_double(-7.125);
  q.reset(u0);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(q.step(u0).raw, u0.raw);
  q.reset(qsmf::q16_16::from_double(1.0), qsmf::q16_16::from_double(4.0));
  EXPECT_EQ(q.value().raw, 65536);
  EXPECT_NEAR(q.derivative().to_double(), 4.0, 0.01);

  d.reset(std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_EQ(d.value(), 0.0);
}

// Full-scale inputs held for thousands of samples: the output saturates (counted) and never
// wraps; UBSan (asan preset) checks that no intermediate overflows.
TEST(ButterworthFixed, ExtremesHeldForThousandsOfSamples) {
  using Q = qsmf::q16_16;
  for (const double fc : {0.5, 10.0, 499.0}) {
    Butterworth<Q> f{{fc, 1e-3}};
    for (int k = 0; k < 5000; ++k) f.step(Q::from_raw(Q::raw_max));
    EXPECT_EQ(f.value().raw, Q::raw_max) << "fc " << fc;
    for (int k = 0; k < 5000; ++k) f.step(Q::from_raw(Q::raw_min));
    EXPECT_EQ(f.value().raw, Q::raw_min) << "fc " << fc;
    // Alternating full scale: the output stays in range and ends up near the mean.
    for (int k = 0; k < 20000; ++k) f.step(Q::from_raw(k % 2 ? Q::raw_max : Q::raw_min));
    if (fc < 100.0) { EXPECT_LT(std::abs(f.value().to_double()), 1.0) << "fc " << fc; }
    EXPECT_GE(f.derivative().raw, Q::raw_min);
  }
  Butterworth<Q> f{{499.0, 1e-3}};
  for (int k = 0; k < 3000; ++k) f.step(Q::from_raw((k / 3) % 2 ? Q::raw_max : Q::raw_min));
  EXPECT_GT(f.saturated(), 0u);  // the near-Nyquist overshoot does not fit and is counted
}

}  // namespace
