// The fixed-point filter (qsmf::Filter<Q<Int, Frac>> = FixedFilter<Qt, Guard>) against the double
// filter on representative signals, its exactness properties, saturation with extreme inputs, and
// the FixedCoeffs status table.
//
// Two error figures, both in LSB of the sample format (each test prints its own):
//  - arithmetic: against Filter<double> built with the parameters the fixed filter actually uses
//    (F_eff = c / (2^S T^2), alpha_eff = (alpha c) / c after rounding both to the internal scale
//    S). This is the error of the integer step itself: 1/2 LSB of output rounding plus the
//    1/2 LSB-of-S roundings of v*, carried along the arcs (hidden by the guard bits).
//  - total: against Filter<double> with the nominal parameters. Rounding c changes F by a
//    relative delta = |c - c_exact| / c_exact, which moves x1 by up to delta * A over a transient
//    of height A; the bound is arithmetic + delta * (max u - min u) in LSB, delta per setup.
// Derivative: x2 = v/T has resolution 2^-S / T, so its bound is in those units (plus the 1/2 LSB
// of rounding to the format).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "qsmf/qsmf.hpp"

namespace {

using qsmf::q16_16;
using qsmf::q1_15;
using qsmf::q24_8;
using qsmf::q8_24;
using q12_20 = qsmf::Q<int32_t, 20>;

struct Signal {
  std::string name;
  qsmf::Params<double> p;
  double x0;
  std::vector<double> u;
};

// Representative signals in a given unit range: steps, a sine, noise with impulses, and (chosen by
// the caller's range) encoder-like counts and ultrasonic-like distances with dropouts.
std::vector<Signal> signals_for(double range, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const qsmf::Params<double> p{200.0, 4.0, 0.001};
  std::vector<Signal> out;
  {
    Signal s{"steps", p, 0.0, {}};
    for (const double level : {0.01, 0.3, -0.2, 0.05, -0.05})
      for (int k = 0; k < 3000; ++k) s.u.push_back(level * range);
    out.push_back(s);
  }
  {
    Signal s{"sine", p, 0.0, {}};
    for (int k = 0; k < 6000; ++k)
      s.u.push_back(0.005 * range * std::sin(2.0 * M_PI * 0.8 * k * 0.001));
    out.push_back(s);
  }
  {
    Signal s{"noisy_impulses", p, 0.05 * range, {}};
    for (int k = 0; k < 8000; ++k) {
      double v = 0.05 * range + 0.01 * range * std::sin(2.0 * M_PI * 0.7 * k * 0.001) +
                 1e-3 * range * n(rng);
      if (U(rng) < 0.02) v += (U(rng) - 0.5) * 0.4 * range;
      s.u.push_back(v);
    }
    out.push_back(s);
  }
  return out;
}

Signal encoder_like(uint64_t seed) {  // raw counts of a 2^18-count encoder, 1 kHz, <= 50 counts/ms
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Signal s{"encoder_counts", {2e6, 4.0, 0.001}, 0.0, {}};
  for (int k = 0; k < 8000; ++k) {
    double v = std::round(30000.0 * std::sin(2.0 * M_PI * 0.25 * k * 0.001));
    if (U(rng) < 0.005) v += 5000.0;  // a glitch
    s.u.push_back(v);
  }
  return s;
}

Signal ultrasonic_like(uint64_t seed) {  // cm at 100 Hz with dropouts to 0 and 80 (paper 4.1)
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Signal s{"ultrasonic_cm", {50.0, 4.0, 0.01}, 56.0, {}};
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 0.01;
    double v = 56.0 - 20.0 * std::fmin(1.0, std::fmax(0.0, (t - 4.0) / 8.0)) + 0.3 * n(rng);
    if (U(rng) < 0.05) v = 0.0;
    if (U(rng) < 0.03) v = 80.0;
    s.u.push_back(v);
  }
  return s;
}

struct Errors {
  double x1 = 0, x2 = 0;  // x1 in LSB of the format; x2 in units of 2^-S / T
  uint32_t saturated = 0;
};

template <class F> Errors compare(const Signal& s, bool effective) {
  using Qt = decltype(F{s.p}.value());
  F f{s.p};
  EXPECT_EQ(f.coeffs().status(), qsmf::Status::ok) << s.name;
  const int S = F::coeffs_type::scale;
  const double one_s = std::ldexp(1.0, S);
  qsmf::Params<double> pd = s.p;
  if (effective) {
    pd.F = double(f.coeffs().c) / one_s / (s.p.T * s.p.T);
    pd.alpha = double(f.coeffs().ac) / double(f.coeffs().c);
  }
  qsmf::Filter<double> d{pd};
  const Qt x0 = Qt::from_double(s.x0);
  f.reset(x0);
  d.reset(x0.to_double());
  const double lsb = std::ldexp(1.0, -Qt::frac_bits);
  const double x2_unit = std::ldexp(1.0, -S) / s.p.T;
  Errors e;
  for (const double v : s.u) {
    const Qt q = Qt::from_double(v);
    f.step(q);
    d.step(q.to_double());
    e.x1 = std::fmax(e.x1, std::fabs(f.value().to_double() - d.value()) / lsb);
    // The derivative is also rounded to the format (1/2 LSB) before the comparison, and
    // saturates at the format's range (q1_15: +-1 unit/s), where it is not compared.
    if (std::fabs(d.derivative()) < Qt::from_raw(Qt::raw_max).to_double()) {
      const double dx2 = std::fabs(f.derivative().to_double() - d.derivative()) - 0.5 * lsb;
      e.x2 = std::fmax(e.x2, dx2 / x2_unit);
    }
  }
  e.saturated = f.saturated();
  return e;
}

template <class F> void check_format(const char* fmt, const std::vector<Signal>& sigs,
                                     double arith_lsb, double x2_bound) {
  for (const Signal& s : sigs) {
    const F f{s.p};
    const int S = F::coeffs_type::scale;
    const double c_exact = s.p.F * s.p.T * s.p.T * std::ldexp(1.0, S);
    const double delta = std::fabs(double(f.coeffs().c) - c_exact) / c_exact;
    double lo = s.x0, hi = s.x0;
    for (const double v : s.u) lo = std::fmin(lo, v), hi = std::fmax(hi, v);
    using Qt = decltype(f.value());
    const double total_lsb = arith_lsb + delta * (hi - lo) * std::ldexp(1.0, Qt::frac_bits);
    const Errors a = compare<F>(s, true);
    const Errors t = compare<F>(s, false);
    std::printf(
        "[fixed] %-10s %-15s S=%d c=%-8d arithmetic: x1 %5.2f LSB (bound %g), x2 %5.2f (bound %g);"
        " total: x1 %7.2f LSB (bound %.1f)\n",
        fmt, s.name.c_str(), S, int(f.coeffs().c), a.x1, arith_lsb, a.x2, x2_bound, t.x1,
        total_lsb);
    EXPECT_LE(a.x1, arith_lsb) << fmt << " " << s.name;
    EXPECT_LE(a.x2, x2_bound) << fmt << " " << s.name;
    EXPECT_LE(t.x1, total_lsb) << fmt << " " << s.name;
    EXPECT_EQ(a.saturated, 0u) << fmt << " " << s.name << ": the signal must stay within v's range";
  }
}

// Bounds: measured maxima (ctest -R FixedVsDouble -V) with a margin, in the comment of each.
TEST(FixedVsDouble, Q16_16) {  // measured: x1 0.65 LSB, x2 11.4
  auto sigs = signals_for(1000.0, 1);
  sigs.push_back(ultrasonic_like(2));
  check_format<qsmf::Filter<q16_16>>("q16_16", sigs, 1.0, 16.0);
}
TEST(FixedVsDouble, Q8_24) {  // 4 guard bits only: the roundings of v* show, measured x1 24.5 LSB
  check_format<qsmf::Filter<q8_24>>("q8_24", signals_for(100.0, 3), 32.0, 64.0);
}
TEST(FixedVsDouble, Q24_8) {  // raw encoder counts; measured x1 0.57 LSB, x2 230 (0.22 counts/s)
  auto sigs = signals_for(1e5, 4);
  for (auto& s : sigs) s.p.F = 2e6;  // counts/s^2: an encoder's scale
  sigs.push_back(encoder_like(5));
  check_format<qsmf::Filter<q24_8>>("q24_8", sigs, 1.0, 512.0);
}
TEST(FixedVsDouble, CustomQ12_20Guard6) {  // FixedFilter<Q<int32_t, 20>, 6>: S = 26
  check_format<qsmf::FixedFilter<q12_20, 6>>("q12_20/G6", signals_for(1000.0, 6), 4.0, 16.0);
}
TEST(FixedVsDouble, Q1_15) {  // 16-bit samples in [-1, 1)
  check_format<qsmf::Filter<q1_15>>("q1_15", signals_for(1.0, 7), 1.0, 16.0);
}

// Fixed point also reaches (u, 0) exactly (raw), without overshoot, and stays there.
template <class Qt> void check_exact_step(double A, qsmf::Params<double> p) {
  qsmf::Filter<Qt> f{p};
  const Qt u = Qt::from_double(A);
  bool settled = false;
  for (int k = 0; k < 40000; ++k) {
    const Qt y = f.step(u);
    ASSERT_LE(std::abs(int64_t(y.raw)), std::abs(int64_t(u.raw))) << "overshoot at " << k;
    if (settled) {
      ASSERT_EQ(y.raw, u.raw) << "left the target at " << k;
      ASSERT_EQ(f.state().v, 0) << "chattering at " << k;
    }
    settled = settled || (f.state().x1 == int64_t(u.raw) * (int64_t(1) << f.coeffs().guard) &&
                          f.state().v == 0);
  }
  EXPECT_TRUE(settled) << A;
  EXPECT_EQ(f.derivative().raw, 0);
  EXPECT_EQ(f.saturated(), 0u);
}

TEST(FixedProperties, StepFromRestReachesTargetExactly) {
  const qsmf::Params<double> p{200.0, 4.0, 0.001};
  for (const double A : {1.0, -0.37, 123.456, 3e-4, -2500.0}) check_exact_step<q16_16>(A, p);
  for (const double A : {1.0, -0.37, 100.0, 3e-6}) check_exact_step<q8_24>(A, p);
  for (const double A : {1.0, -37.0, 5000.0}) check_exact_step<q24_8>(A, {2e4, 4.0, 0.001});
  for (const double A : {0.5, -0.9}) check_exact_step<q1_15>(A, p);
}

// The internal state is odd under u -> -u (the output's round-half-up is not, by 1 LSB at ties).
TEST(FixedProperties, SymmetricUnderNegation) {
  const qsmf::Params<double> p{200.0, 4.0, 0.001};
  qsmf::Filter<q16_16> a{p}, b{p};
  for (const Signal& s : signals_for(1000.0, 9)) {
    for (const double v : s.u) {
      const q16_16 q = q16_16::from_double(v);
      a.step(q);
      b.step(q16_16::from_raw(int32_t(-q.raw)));
      ASSERT_EQ(a.state().x1, -b.state().x1);
      ASSERT_EQ(a.state().v, -b.state().v);
    }
  }
}

// Split input, copies and the free step on shared coefficients all give the same bits.
TEST(FixedProperties, StateCarryOverAndSharedCoefficients) {
  const qsmf::Params<double> p{200.0, 4.0, 0.001};
  const qsmf::FixedCoeffs<q16_16> k{p};
  const auto sig = signals_for(1000.0, 10)[2].u;
  qsmf::Filter<q16_16> whole{p};
  qsmf::FixedFilter<q16_16> part{k};
  qsmf::FixedState shared{};
  for (size_t i = 0; i < sig.size(); ++i) {
    const q16_16 q = q16_16::from_double(sig[i]);
    const q16_16 y = whole.step(q);
    ASSERT_EQ(qsmf::step(k, shared, q).raw, y.raw);
    if (i == sig.size() / 3) {
      const auto copy = part;  // continue on a copy from here on
      part = copy;
    }
    ASSERT_EQ(part.step(q).raw, y.raw);
  }
  EXPECT_EQ(whole.derivative().raw, part.derivative().raw);
}

// reset(x1, x2) sets the value exactly and the derivative to within the resolution of v.
TEST(FixedProperties, Reset) {
  qsmf::Filter<q16_16> f{{200.0, 4.0, 0.001}};
  f.reset(q16_16::from_double(12.5), q16_16::from_double(-3.25));
  EXPECT_EQ(f.value().raw, q16_16::from_double(12.5).raw);
  EXPECT_NEAR(f.derivative().to_double(), -3.25, 1e-4);
  f.reset(q16_16::from_double(-7.0));
  EXPECT_EQ(f.value().raw, q16_16::from_double(-7.0).raw);
  EXPECT_EQ(f.derivative().raw, 0);
  EXPECT_EQ(f.rejected(), 0u);  // every raw value is a valid sample
  // A derivative beyond v's range saturates instead of wrapping.
  f.reset(q16_16::from_double(0.0), q16_16::from_raw(q16_16::raw_max));
  EXPECT_GT(f.derivative().raw, 0);
}

// Extreme inputs held and alternated for 12 000 samples with gentle and violent parameters: no UB
// (the asan preset runs this under UBSan), the step's rules kept at the bounds of the "Scaling and
// overflow" comment, the derivative right there too, and saturated() counting exactly when a
// bound was hit.
template <class Qt> void check_extremes(qsmf::Params<double> p, bool expect_saturation) {
  using raw = typename Qt::raw_type;
  constexpr int G = qsmf::default_guard(Qt::frac_bits);
  const int64_t x1_max = int64_t(Qt::raw_max) * (int64_t(1) << G);
  const int64_t x1_min = int64_t(Qt::raw_min) * (int64_t(1) << G);
  uint32_t total_saturated = 0;
  for (int pattern = 0; pattern < 5; ++pattern) {
    qsmf::Filter<Qt> f{p};
    ASSERT_EQ(f.coeffs().status(), qsmf::Status::ok);
    for (int k = 0; k < 12000; ++k) {
      const raw r = pattern == 0   ? Qt::raw_max
                    : pattern == 1 ? Qt::raw_min
                    : pattern == 2 ? (k % 2 ? Qt::raw_max : Qt::raw_min)
                    : pattern == 3 ? ((k / 1000) % 2 ? Qt::raw_max : Qt::raw_min)
                                   : ((k / 3) % 2 ? Qt::raw_min : raw(0));
      const uint32_t before = f.saturated();
      const qsmf::FixedState s0 = f.state();
      const Qt y = f.step(Qt::from_raw(r));
      // The step clamps x1 and v to their bounds by construction; what it must keep besides is
      // the acceleration bound of (21), |change of v| <= alpha*c, and x1 integrating v.
      ASSERT_LE(std::llabs(int64_t(f.state().v) - int64_t(s0.v)), int64_t(f.coeffs().ac)) << k;
      if (f.state().x1 != x1_min && f.state().x1 != x1_max) {
        ASSERT_EQ(f.state().x1 - s0.x1, int64_t(f.state().v)) << k;
      }
      ASSERT_EQ(y.raw, f.value().raw);
      // x2 = v/T within 1.5 LSB of the exact quotient (1/2 for the rounding, and the factor
      // round(2^K/T) is off by at most 2^-31 relative, 1 LSB of a full-range x2), saturated to
      // the format.
      const double x2 = std::clamp(double(f.state().v) / std::ldexp(1.0, G) / p.T,
                                   double(Qt::raw_min), double(Qt::raw_max));
      ASSERT_LE(std::fabs(double(f.derivative().raw) - x2), 1.5) << k;
      const bool at_bound = f.state().x1 == x1_min || f.state().x1 == x1_max ||
                            std::abs(int64_t(f.state().v)) == 0x7FFFFFFF;
      if (f.saturated() != before) {
        ASSERT_TRUE(at_bound) << "counted without hitting a bound, k " << k;
      }
      if (!at_bound) { ASSERT_EQ(f.saturated(), before) << k; }
    }
    total_saturated += f.saturated();
  }
  std::printf("[saturation] F=%g alpha=%g: %u saturated steps in 5 x 12000\n", p.F, p.alpha,
              total_saturated);
  if (expect_saturation) {
    EXPECT_GT(total_saturated, 0u);
  } else {
    EXPECT_EQ(total_saturated, 0u);
  }
}

TEST(FixedSaturation, ExtremeInputsHeldAndAlternated) {
  // Gentle: F = 200 cannot reach v's bound (8 units/sample) within 12 000 samples.
  check_extremes<q16_16>({200.0, 4.0, 0.001}, false);
  // Violent: c = 0.5 units/sample^2 reaches v's bound of 8 after 16 samples and overshoots
  // the format's edge (alpha = 1 overshoots): both bounds are hit and counted.
  check_extremes<q16_16>({5e5, 1.0, 0.001}, true);
  check_extremes<q8_24>({5e5, 2.0, 0.001}, true);
  check_extremes<q24_8>({2e7, 1.0, 0.001}, true);
  check_extremes<q1_15>({2e6, 1.0, 0.001}, false);  // v spans 16 units/sample, x1 stops at +-1
  check_extremes<q24_8>({2e4, 4.0, 0.001}, false);
}

// x1 at the format's edge with velocity pointing outwards: x1 saturates there (counted), the
// output stays at raw_max, and the filter then brakes back into range.
TEST(FixedSaturation, StateAtTheEdgeMovingOutwards) {
  qsmf::Filter<q16_16> f{{200.0, 4.0, 0.001}};
  f.reset(q16_16::from_raw(q16_16::raw_max), q16_16::from_double(5000.0));  // 5 units/sample
  const q16_16 top = q16_16::from_raw(q16_16::raw_max);
  EXPECT_EQ(f.step(top).raw, q16_16::raw_max);
  EXPECT_EQ(f.saturated(), 1u);
  EXPECT_EQ(f.state().x1, int64_t(q16_16::raw_max) << f.coeffs().guard);
  for (int k = 0; k < 20000; ++k) ASSERT_EQ(f.step(top).raw, q16_16::raw_max);
  EXPECT_EQ(f.derivative().raw, 0);
  EXPECT_GE(f.saturated(), 1u);
  qsmf::Filter<q16_16> g{{200.0, 4.0, 0.001}};
  g.reset(q16_16::from_raw(q16_16::raw_min), q16_16::from_double(-5000.0));
  EXPECT_EQ(g.step(q16_16::from_raw(q16_16::raw_min)).raw, q16_16::raw_min);
  EXPECT_EQ(g.saturated(), 1u);
}

// The counter saturates instead of wrapping.
TEST(FixedSaturation, CounterSaturates) {
  const qsmf::FixedCoeffs<q16_16> k{{5e5, 1.0, 0.001}};
  qsmf::FixedState s{};
  s.saturated = 0xFFFFFFFEu;
  for (int i = 0; i < 100; ++i)
    qsmf::step(k, s, q16_16::from_raw(q16_16::raw_max));  // v hits 8 units/sample
  EXPECT_EQ(s.saturated, 0xFFFFFFFFu);
}

// FixedCoeffs refuses what the format cannot represent, naming why.
TEST(FixedCoeffs, StatusTable) {
  using qsmf::Status;
  struct Row {
    double F, alpha, T;
    Status q16, q8, q24;
  };
  const double nan = std::nan("");
  const Row rows[] = {
      {200.0, 4.0, 0.001, Status::ok, Status::ok, Status::ok},
      {50.0, 4.0, 0.01, Status::ok, Status::ok, Status::ok},
      {0.0, 4.0, 0.001, Status::bad_F, Status::bad_F, Status::bad_F},
      {nan, 4.0, 0.001, Status::bad_F, Status::bad_F, Status::bad_F},
      {200.0, 0.5, 0.001, Status::bad_alpha, Status::bad_alpha, Status::bad_alpha},
      {200.0, 4.0, -1.0, Status::bad_T, Status::bad_T, Status::bad_T},
      {200.0, 4.0, std::numeric_limits<double>::infinity(), Status::bad_T, Status::bad_T,
       Status::bad_T},
      // (alpha + 1) c beyond 2^30 LSB: q16_16 and q8_24 at S = 28 allow < 4 units/sample^2,
      // q24_8 at S = 20 < 1024.
      {1e6, 4.0, 0.001, Status::fixed_overflow, Status::fixed_overflow, Status::ok},  // c = 1
      {1e4, 4.0, 0.1, Status::fixed_overflow, Status::fixed_overflow, Status::ok},    // c = 100
      {1e9, 4.0, 0.001, Status::fixed_overflow, Status::fixed_overflow, Status::fixed_overflow},
      {300.0, 1.0, 1.0, Status::fixed_overflow, Status::fixed_overflow, Status::ok},  // 2c < 1024
      // T of 2^31 s or more cannot be represented for reset() (found by the fuzz target with
      // Guard 0: the cast of T to an integer was undefined behaviour).
      {4.2e-318 * 1e300, 4.0, 8.8e158, Status::fixed_overflow, Status::fixed_overflow,
       Status::fixed_overflow},
      // c below 16 LSB of the internal scale.
      {1e-3, 4.0, 0.001, Status::fixed_resolution, Status::fixed_resolution,
       Status::fixed_resolution},
      {0.5, 4.0, 0.001, Status::ok, Status::ok,
       Status::fixed_resolution},  // c = 134 LSB at S = 28, 0.5 at S = 20
  };
  for (const Row& r : rows) {
    const qsmf::Params<double> p{r.F, r.alpha, r.T};
    EXPECT_EQ(qsmf::FixedFilter<q16_16>::check(p), r.q16)
        << r.F << " " << r.alpha << " " << r.T << ": "
        << qsmf::to_string(qsmf::FixedFilter<q16_16>::check(p));
    EXPECT_EQ(qsmf::FixedFilter<q8_24>::check(p), r.q8) << r.F << " " << r.alpha << " " << r.T;
    EXPECT_EQ(qsmf::FixedFilter<q24_8>::check(p), r.q24) << r.F << " " << r.alpha << " " << r.T;
    EXPECT_EQ(qsmf::FixedCoeffs<q16_16>{p}.status(), qsmf::FixedFilter<q16_16>::check(p));
  }
}

// Guard 0 with a huge T: setup refuses it without undefined behaviour (UBSan in the asan preset).
TEST(FixedCoeffs, HugePeriodWithoutGuardBits) {
  // The fuzz input: F = 4.2e-318 (denormal), T = 8.8e158 s, so c = F T^2 = 3.3 is in range.
  EXPECT_EQ(qsmf::check(qsmf::Params<double>{4.2e-318, 4.0, 8.8e158}), qsmf::Status::ok);
  EXPECT_EQ((qsmf::FixedFilter<q8_24, 0>::check({4.2e-318, 4.0, 8.8e158})),
            qsmf::Status::fixed_overflow);
  EXPECT_EQ((qsmf::FixedFilter<q8_24, 0>::check(
                {1e-3 / (4294967296.0 * 4294967296.0) * 1e6, 4.0, 4294967296.0})),
            qsmf::Status::fixed_overflow);
  EXPECT_EQ((qsmf::FixedFilter<q8_24, 0>::check({200.0, 4.0, 0.001})), qsmf::Status::ok);
}

// Q conversions: round to nearest, saturate, NaN to 0; to_double is exact.
TEST(QFormat, Conversions) {
  EXPECT_EQ(q16_16::from_double(1.0).raw, 65536);
  EXPECT_EQ(q16_16::from_double(-1.0).raw, -65536);
  EXPECT_EQ(q16_16::from_double(1.0 / 131072.0 * 0.999).raw, 0);
  EXPECT_EQ(q16_16::from_double(1.0 / 131072.0 * 1.001).raw, 1);
  EXPECT_EQ(q16_16::from_double(-1.0 / 131072.0 * 1.001).raw, -1);
  EXPECT_EQ(q16_16::from_double(1e9).raw, q16_16::raw_max);
  EXPECT_EQ(q16_16::from_double(-1e9).raw, q16_16::raw_min);
  EXPECT_EQ(q16_16::from_double(std::nan("")).raw, 0);
  EXPECT_EQ(q16_16::from_double(std::numeric_limits<double>::infinity()).raw, q16_16::raw_max);
  EXPECT_EQ(q16_16::raw_max, INT32_MAX);
  EXPECT_EQ(q16_16::raw_min, INT32_MIN);
  EXPECT_EQ(q1_15::raw_max, INT16_MAX);
  EXPECT_EQ(q1_15::raw_min, INT16_MIN);
  EXPECT_EQ(q1_15::from_double(-1.0).raw, -32768);
  for (const int32_t r : {INT32_MIN, -1, 0, 1, 12345, INT32_MAX}) {
    EXPECT_EQ(q8_24::from_double(q8_24::from_raw(r).to_double()).raw, r);
    EXPECT_EQ(q24_8::from_double(q24_8::from_raw(r).to_double()).raw, r);
  }
}

// The fixed filter has no step(u, dt): its period is built into c at setup.
template <class F, class U>
concept has_dt_step = requires(F f, U u) {
  f.step(u, u);
};
template <class F, class U>
concept has_step = requires(F f, U u) {
  f.step(u);
};
static_assert(!has_dt_step<qsmf::Filter<q16_16>, q16_16>);
static_assert(has_step<qsmf::Filter<q16_16>, q16_16>);
static_assert(has_dt_step<qsmf::Filter<float>, float>);
static_assert(
    std::is_same_v<decltype(qsmf::Filter<q16_16>{qsmf::Params<double>{}}.value()), q16_16>);

}  // namespace
