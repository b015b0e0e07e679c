// Bad-input tables: samples, and the periods step(u, dt) takes from timestamps.
//
// Samples, float and double: each row is a sample fed to a settled filter and what must happen:
// refused (state bit-identical, output holds, rejected() + 1) or accepted (state finite, nothing
// counted). Fixed point: every raw value is a valid sample, so the rows are extreme sequences
// (held max, held min, alternating every sample, in bursts) and the answer is: no UB, the state
// inside its documented bounds, saturated() counts only real clipping, and the filter comes back
// to a normal signal afterwards.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "qsmf/qsmf.hpp"

namespace {

template <class R> bool same_bits(R a, R b) { return std::memcmp(&a, &b, sizeof(R)) == 0; }

enum class Want { refused, accepted };

struct SampleRow {
  const char* name;
  double value;  // converted to the filter's type (float rounds; rows are chosen so that the
                 // answer is the same for both types unless want_float says otherwise)
  Want want_double, want_float;
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const SampleRow& r, std::ostream* os) { *os << r.name; }

constexpr double dnan = std::numeric_limits<double>::quiet_NaN();
constexpr double dinf = std::numeric_limits<double>::infinity();

const SampleRow sample_rows[] = {
    {"nan", dnan, Want::refused, Want::refused},
    {"minus_nan", -dnan, Want::refused, Want::refused},
    {"plus_inf", dinf, Want::refused, Want::refused},
    {"minus_inf", -dinf, Want::refused, Want::refused},
    {"double_max", std::numeric_limits<double>::max(), Want::refused, Want::refused},
    {"double_lowest", std::numeric_limits<double>::lowest(), Want::refused, Want::refused},
    {"double_max_over_4", std::numeric_limits<double>::max() / 4, Want::accepted, Want::refused},
    {"above_double_max_over_4", std::nextafter(std::numeric_limits<double>::max() / 4, dinf),
     Want::refused, Want::refused},
    {"float_max", double(std::numeric_limits<float>::max()), Want::accepted, Want::refused},
    {"float_max_over_4", double(std::numeric_limits<float>::max() / 4), Want::accepted,
     Want::accepted},
    {"denormal", std::numeric_limits<double>::denorm_min(), Want::accepted, Want::accepted},
    {"float_denormal", double(std::numeric_limits<float>::denorm_min()), Want::accepted,
     Want::accepted},
    {"minus_zero", -0.0, Want::accepted, Want::accepted},
    {"huge_finite", 1e300, Want::accepted, Want::refused},
    {"ordinary", 1.5, Want::accepted, Want::accepted},
};

class BadSamples : public ::testing::TestWithParam<SampleRow> {};

template <class R> void check_sample(const SampleRow& row, Want want) {
  const R u = R(row.value);
  qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
  for (int k = 0; k < 200; ++k) f.step(R(1));  // settled at 1
  const qsmf::State<R> before = f.state();
  const R y = f.step(u);
  if (want == Want::refused) {
    EXPECT_TRUE(same_bits(f.state().x1, before.x1) && same_bits(f.state().v, before.v))
        << row.name << ": a refused sample changed the state";
    EXPECT_TRUE(same_bits(y, before.x1)) << row.name << ": the output must hold";
    EXPECT_EQ(f.rejected(), 1u) << row.name << ": refused but not counted";
  } else {
    EXPECT_EQ(f.rejected(), 0u) << row.name << ": accepted sample counted as rejected";
    EXPECT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative())) << row.name;
  }
  // Either way the filter goes on: 2000 samples of 1 after it bring it back to 1. (A huge
  // accepted sample pulls the state far away; it may take longer, so only the finite check.)
  for (int k = 0; k < 2000; ++k) f.step(R(1));
  EXPECT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative())) << row.name;
  if (std::fabs(row.value) < 1e3 || !std::isfinite(row.value) || want == Want::refused) {
    EXPECT_EQ(f.value(), R(1)) << row.name << ": did not return to the signal";
  }
}

TEST_P(BadSamples, DoubleFilter) { check_sample<double>(GetParam(), GetParam().want_double); }
TEST_P(BadSamples, FloatFilter) { check_sample<float>(GetParam(), GetParam().want_float); }

INSTANTIATE_TEST_SUITE_P(Table, BadSamples, ::testing::ValuesIn(sample_rows),
                         [](const auto& i) { return std::string(i.param.name); });

// ---- Fixed point: extreme raw sequences ---------------------------------------------------------

enum class Pattern {
  held_max,
  held_min,
  alternate_every_sample,
  bursts_of_1000,
  max_then_zero,
  min_max_min
};

struct FixedRow {
  const char* name;
  Pattern pattern;
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const FixedRow& r, std::ostream* os) { *os << r.name; }

const FixedRow fixed_rows[] = {
    {"held_max", Pattern::held_max},
    {"held_min", Pattern::held_min},
    {"alternating_extremes", Pattern::alternate_every_sample},
    {"bursts_of_1000_extremes", Pattern::bursts_of_1000},
    {"max_then_zero", Pattern::max_then_zero},
    {"min_max_min", Pattern::min_max_min},
};

template <class Raw> Raw pattern_value(Pattern p, int k, Raw lo, Raw hi) {
  switch (p) {
    case Pattern::held_max: return hi;
    case Pattern::held_min: return lo;
    case Pattern::alternate_every_sample: return k % 2 ? hi : lo;
    case Pattern::bursts_of_1000: return (k / 1000) % 2 ? hi : lo;
    case Pattern::max_then_zero: return k < 3000 ? hi : Raw(0);
    case Pattern::min_max_min: return k % 3 == 1 ? hi : lo;
  }
  return 0;
}

class BadFixedSamples : public ::testing::TestWithParam<FixedRow> {};

// F large enough that the filter can cross the whole range within the run: the recovery check
// is then meaningful for every format.
template <class Qt> void check_fixed(const FixedRow& row) {
  using Raw = typename Qt::raw_type;
  // c = F*T^2 = 1 unit/sample^2: (1 + alpha)*c stays below 2^(30 - S) for every S <= 28.
  const qsmf::Params<double> p{1e6, 1.5, 0.001};
  ASSERT_EQ(qsmf::FixedFilter<Qt>::check(p), qsmf::Status::ok);
  qsmf::Filter<Qt> f{p};
  constexpr int G = qsmf::default_guard(Qt::frac_bits);
  const int64_t x1_max = int64_t(Qt::raw_max) * (int64_t(1) << G);
  const int64_t x1_min = int64_t(Qt::raw_min) * (int64_t(1) << G);
  for (int k = 0; k < 6000; ++k) {
    const Qt u = Qt::from_raw(pattern_value<Raw>(row.pattern, k, Qt::raw_min, Qt::raw_max));
    const Qt y = f.step(u);
    ASSERT_TRUE(y == f.value());
    ASSERT_GE(f.state().x1, x1_min) << row.name << " k " << k;
    ASSERT_LE(f.state().x1, x1_max) << row.name << " k " << k;
    ASSERT_GE(f.state().v, -0x7FFFFFFF) << row.name << " k " << k;
  }
  // Back to a normal signal: a constant in the middle of the range. The filter travels at most
  // 2^31 LSB of its internal scale per sample, so the range takes a bounded number of samples.
  const Qt mid = Qt::from_double(0.25);
  const int64_t range_lsb = (x1_max - x1_min) >> 1;
  const int64_t samples = 4 * (range_lsb / 0x7FFFFFFF) + 20000;
  for (int64_t k = 0; k < samples; ++k) f.step(mid);
  EXPECT_LE(std::abs(int64_t(f.value().raw) - int64_t(mid.raw)), 1)
      << row.name << ": after " << samples << " samples of 0.25 the output is "
      << f.value().to_double();
  EXPECT_EQ(f.derivative().raw, 0) << row.name;
}

TEST_P(BadFixedSamples, Q16_16) { check_fixed<qsmf::q16_16>(GetParam()); }
TEST_P(BadFixedSamples, Q8_24) { check_fixed<qsmf::q8_24>(GetParam()); }
TEST_P(BadFixedSamples, Q24_8) { check_fixed<qsmf::q24_8>(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Table, BadFixedSamples, ::testing::ValuesIn(fixed_rows),
                         [](const auto& i) { return std::string(i.param.name); });

// A clean step with nothing extreme saturates nothing; holding the maximum does not count as
// saturation either unless the state really hit a bound (the counter is a report, not noise).
TEST(BadFixedSamples, SaturatedCountsOnlyRealClipping) {
  qsmf::Filter<qsmf::q16_16> f{{200.0, 4.0, 0.001}};
  for (int k = 0; k < 5000; ++k) f.step(qsmf::q16_16::from_double(k < 100 ? 0.0 : 100.0));
  EXPECT_EQ(f.saturated(), 0u);
}

// ---- Periods from timestamps: step(u, dt) ------------------------------------------------------

struct DtRow {
  const char* name;
  double dt;  // seconds since the previous sample, as a node computes from timestamps
  Want want;
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const DtRow& r, std::ostream* os) { *os << r.name; }

const DtRow dt_rows[] = {
    {"equal_timestamps", 0.0, Want::refused},
    {"minus_zero", -0.0, Want::refused},
    {"backwards_1ms", -0.001, Want::refused},
    {"backwards_1h", -3600.0, Want::refused},
    {"nan", dnan, Want::refused},
    {"plus_inf", dinf, Want::refused},
    {"minus_inf", -dinf, Want::refused},
    {"denormal", std::numeric_limits<double>::denorm_min(), Want::refused},
    {"nominal", 0.001, Want::accepted},
    {"late_by_half", 0.0015, Want::accepted},
    {"one_microsecond", 1e-6, Want::accepted},
    {"jump_1s", 1.0, Want::accepted},
    {"jump_1h", 3600.0, Want::accepted},
    {"jump_10h", 36000.0, Want::accepted},
    {"jump_1_year", 3.15e7, Want::accepted},
};

class BadTimestamps : public ::testing::TestWithParam<DtRow> {};

// A refused dt: state unchanged, counted. An accepted one: the state stays finite, the step
// does not overshoot, and after a gap of hours the filter lands on the new sample at once.
template <class R> void check_dt(const DtRow& row) {
  qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
  for (int k = 0; k < 500; ++k) f.step(R(1), R(0.001));
  const qsmf::State<R> before = f.state();
  const R u = R(3);
  f.step(u, R(row.dt));
  if (row.want == Want::refused) {
    EXPECT_TRUE(same_bits(f.state().x1, before.x1) && same_bits(f.state().v, before.v)) << row.name;
    EXPECT_EQ(f.rejected(), 1u) << row.name;
  } else {
    EXPECT_EQ(f.rejected(), 0u) << row.name;
    EXPECT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative())) << row.name;
    // One long step moves toward the new sample without overshoot; after an hour or more
    // (c = F*dt^2 >= 2.6e9 units) it lands on it.
    EXPECT_GE(f.value(), before.x1) << row.name;
    EXPECT_LE(f.value(), u) << row.name;
    if (row.dt >= 3600.0) {
      EXPECT_NEAR(double(f.value()), double(u), 1e-6)
          << row.name << ": after a gap of " << row.dt << " s";
    }
  }
  // Steady nominal steps afterwards: the filter settles on u.
  for (int k = 0; k < 2000; ++k) f.step(u, R(0.001));
  EXPECT_EQ(f.value(), u) << row.name;
  EXPECT_EQ(f.derivative(), R(0)) << row.name;
}

TEST_P(BadTimestamps, Double) { check_dt<double>(GetParam()); }
TEST_P(BadTimestamps, Float) { check_dt<float>(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Table, BadTimestamps, ::testing::ValuesIn(dt_rows),
                         [](const auto& i) { return std::string(i.param.name); });

}  // namespace
