// Bad-input table: parameters, through every validator a user reaches: Filter<R>::check() for double and
// float, FixedFilter<>::check() for each fixed format, the comparators' check(), and a HAL
// Channel's setup_error(). Each row states what every validator must answer; a second test runs
// every row that a validator ACCEPTS on extreme inputs and requires a finite, bounded state
// (what "check() refuses what the step cannot handle" means).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "qsmf/comparators.hpp"
#include "qsmf/comparators/butterworth.hpp"
#include "qsmf/comparators/butterworth_fixed.hpp"
#include "qsmf/comparators/median.hpp"
#include "qsmf/comparators/one_euro.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/qsmf.hpp"

namespace {

using qsmf::Status;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double dmax = std::numeric_limits<double>::max();
constexpr double denorm = std::numeric_limits<double>::denorm_min();
constexpr double dmin = std::numeric_limits<double>::min();
constexpr double fmax = double(std::numeric_limits<float>::max());
constexpr double fmin = double(std::numeric_limits<float>::min());
constexpr double fdenorm = double(std::numeric_limits<float>::denorm_min());

// "any" marks a cell whose answer the row does not pin down; the safety test still runs it if
// the validator says ok.
constexpr Status any = Status(255);
// "refused" marks a cell that must be refused, by whichever check comes first.
constexpr Status refused = Status(254);

struct ParamRow {
  const char* name;
  double F, alpha, T;
  Status dbl, flt, q16_16, q8_24, q24_8;
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const ParamRow& r, std::ostream* os) { *os << r.name; }

// Fixed formats hold c = F*T^2 with S = Frac + Guard internal fraction bits (S is 24 to 28 for
// the default guard bits): c*2^S must be >= 15.5 LSB (resolution) and c*2^S*(1 + alpha) < 2^30
// (overflow). The Q rows sit clearly beyond those limits for every S in [20, 28] (q24_8 has the
// fewest, 20 or 24 depending on the core's default guard bits).
const ParamRow param_rows[] = {
    {"paper", 200, 4, 0.001, Status::ok, Status::ok, Status::ok, Status::ok, Status::ok},
    {"alpha_1_is_esds_be", 200, 1, 0.001, Status::ok, Status::ok, Status::ok, Status::ok,
     Status::ok},
    {"F_zero", 0, 4, 0.001, Status::bad_F, Status::bad_F, Status::bad_F, Status::bad_F,
     Status::bad_F},
    {"F_negative", -200, 4, 0.001, Status::bad_F, Status::bad_F, Status::bad_F, Status::bad_F,
     Status::bad_F},
    {"F_nan", nan, 4, 0.001, Status::bad_F, Status::bad_F, Status::bad_F, Status::bad_F,
     Status::bad_F},
    {"F_inf", inf, 4, 0.001, Status::bad_F, Status::bad_F, Status::bad_F, Status::bad_F,
     Status::bad_F},
    {"F_minus_inf", -inf, 4, 0.001, Status::bad_F, Status::bad_F, Status::bad_F, Status::bad_F,
     Status::bad_F},
    // 5e-324 is a valid double F, but F*T^2 underflows to 0; in float the F itself rounds to 0.
    {"F_denormal", denorm, 4, 0.001, Status::bad_range, Status::bad_F, Status::bad_range,
     Status::bad_range, Status::bad_range},
    {"alpha_below_1", 200, 0.999, 0.001, Status::bad_alpha, Status::bad_alpha, Status::bad_alpha,
     Status::bad_alpha, Status::bad_alpha},
    {"alpha_zero", 200, 0, 0.001, Status::bad_alpha, Status::bad_alpha, Status::bad_alpha,
     Status::bad_alpha, Status::bad_alpha},
    {"alpha_negative", 200, -4, 0.001, Status::bad_alpha, Status::bad_alpha, Status::bad_alpha,
     Status::bad_alpha, Status::bad_alpha},
    {"alpha_nan", 200, nan, 0.001, Status::bad_alpha, Status::bad_alpha, Status::bad_alpha,
     Status::bad_alpha, Status::bad_alpha},
    {"alpha_inf", 200, inf, 0.001, Status::bad_alpha, Status::bad_alpha, Status::bad_alpha,
     Status::bad_alpha, Status::bad_alpha},
    {"T_zero", 200, 4, 0, Status::bad_T, Status::bad_T, Status::bad_T, Status::bad_T,
     Status::bad_T},
    {"T_negative", 200, 4, -0.001, Status::bad_T, Status::bad_T, Status::bad_T, Status::bad_T,
     Status::bad_T},
    {"T_nan", 200, 4, nan, Status::bad_T, Status::bad_T, Status::bad_T, Status::bad_T,
     Status::bad_T},
    {"T_inf", 200, 4, inf, Status::bad_T, Status::bad_T, Status::bad_T, Status::bad_T,
     Status::bad_T},
    // T = 5e-324: 1/T overflows (double); in float T rounds to 0.
    {"T_denormal", 200, 4, denorm, Status::bad_range, Status::bad_T, Status::bad_range,
     Status::bad_range, Status::bad_range},
    // F*T^2 = 1e-6*1e-40 underflows in float only.
    // (A Q format sees a positive c far below its resolution.)
    {"FT2_underflows_float", 1e-40, 1, 1e-3, Status::ok, Status::bad_range,
     Status::fixed_resolution, Status::fixed_resolution, Status::fixed_resolution},
    // c = 1e30*1e10 = 1e40 overflows float, is fine in double, and is far beyond a Q format.
    {"FT2_overflows_float", 1e30, 1, 1e5, Status::ok, Status::bad_range, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"alpha_c_overflows_double", dmax / 2, 4, 1, Status::bad_range, Status::bad_F,
     Status::bad_range, Status::bad_range, Status::bad_range},
    // The Q-format boundaries: c*(1 + alpha) reaches 2^30 LSB; c below 16 LSB.
    {"FT2_overflows_Q", 1e6, 4, 0.1, Status::ok, Status::ok, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"alpha_c_overflows_Q", 200, 1e6, 0.01, Status::ok, Status::ok, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"FT2_below_Q_resolution", 0.01, 4, 0.001, Status::ok, Status::ok, Status::fixed_resolution,
     Status::fixed_resolution, Status::fixed_resolution},
    {"FT2_at_Q_resolution", 20, 4, 0.001, Status::ok, Status::ok, Status::ok, Status::ok,
     Status::ok},
    // 1/T = 1e15 per second: x2 = v/T needs 1/T * 2^-Guard < 2^31 (Guard <= 19 here).
    {"inv_T_overflows_Q", 1e26, 1, 1e-15, Status::ok, Status::ok, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    // T >= 2^31 s: T*2^shift cannot be held in 32 bits (fuzz known bug q8_24_huge_T_cast_ub).
    {"T_beyond_2e31_s", 4.20928e-318, 4, 8.786947356069198e158, Status::ok, Status::bad_F,
     Status::fixed_overflow, Status::fixed_overflow, Status::fixed_overflow},
    // c = F*T^2 = 1e308: the step moves x1 by up to c, past DBL_MAX (fuzz known bug
    // c_near_max_x1_inf), so it must be refused.
    {"c_near_double_max", 1e300, 1, 1e4, refused, Status::bad_F, refused, refused, refused},
    {"c_max_over_16", dmax / 16, 1, 1, Status::ok, Status::bad_F, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    // The edges of each float type (rows formerly in tests/core/test_bad_input.cpp, one table
    // now): (alpha + 1) c <= max/4 is the limit, c must not underflow to 0, 1/T must be finite.
    {"F_minus_zero", -0.0, 4, 0.001, Status::bad_F, Status::bad_F, Status::bad_F, Status::bad_F,
     Status::bad_F},
    // 1 - 2^-53 rounds to 1 in float, where it is ESDS-BE; 1 - 2^-24 does not.
    {"alpha_one_double_ulp_below_1", 200, 1.0 - 0x1p-53, 0.001, Status::bad_alpha, Status::ok,
     Status::bad_alpha, Status::bad_alpha, Status::bad_alpha},
    {"alpha_one_float_ulp_below_1", 200, 1.0 - 0x1p-24, 0.001, Status::bad_alpha, Status::bad_alpha,
     Status::bad_alpha, Status::bad_alpha, Status::bad_alpha},
    {"FT2_underflows_double", dmin, 1, dmin, Status::bad_range, Status::bad_F, Status::bad_range,
     Status::bad_range, Status::bad_range},
    {"FT2_underflows_float_normal", fmin, 1, fmin, Status::ok, Status::bad_range,
     Status::fixed_resolution, Status::fixed_resolution, Status::fixed_resolution},
    // T = the least float denormal: T^2 underflows and 1/T overflows in float only.
    {"T_float_denormal", 1, 1, fdenorm, Status::ok, Status::bad_range, Status::fixed_resolution,
     Status::fixed_resolution, Status::fixed_resolution},
    {"FT2_overflows_double", dmax, 1, 2, Status::bad_range, Status::bad_F, Status::bad_range,
     Status::bad_range, Status::bad_range},
    {"T2_overflows_double", 1, 1, dmax, Status::bad_range, Status::bad_T, Status::bad_range,
     Status::bad_range, Status::bad_range},
    {"T2_overflows_float", 1, 1, fmax, Status::ok, Status::bad_range, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"alpha_c_overflows_float", fmax / 2, 4, 1, Status::ok, Status::bad_range,
     Status::fixed_overflow, Status::fixed_overflow, Status::fixed_overflow},
    {"c_at_double_limit", dmax / 8, 1, 1, Status::ok, Status::bad_F, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"c_above_double_limit", dmax / 7, 1, 1, Status::bad_range, Status::bad_F, Status::bad_range,
     Status::bad_range, Status::bad_range},
    {"alpha_c_above_double_limit", dmax / 19, 4, 1, Status::bad_range, Status::bad_F,
     Status::bad_range, Status::bad_range, Status::bad_range},
    {"alpha_c_at_double_limit", dmax / 21, 4, 1, Status::ok, Status::bad_F, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"c_at_float_limit", fmax / 8, 1, 1, Status::ok, Status::ok, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"c_above_float_limit", fmax / 7, 1, 1, Status::ok, Status::bad_range, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    {"alpha_c_above_float_limit", fmax / 19, 4, 1, Status::ok, Status::bad_range,
     Status::fixed_overflow, Status::fixed_overflow, Status::fixed_overflow},
    {"alpha_c_at_float_limit", fmax / 21, 4, 1, Status::ok, Status::ok, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
    // c = F T^2 at the float maximum (fuzz: x1 went to Inf).
    {"c_near_float_max", fmax * 1e-8, 1, 1e4, Status::ok, Status::bad_range, Status::fixed_overflow,
     Status::fixed_overflow, Status::fixed_overflow},
};

std::string row_name(const ::testing::TestParamInfo<ParamRow>& i) { return i.param.name; }

class BadParams : public ::testing::TestWithParam<ParamRow> {};

void expect_status(Status got, Status want, const char* who, const ParamRow& r) {
  if (want == any) return;
  if (want == refused) {
    EXPECT_NE(int(got), int(Status::ok))
        << r.name << ": " << who << " accepted what the table says it must refuse";
    return;
  }
  EXPECT_EQ(int(got), int(want)) << r.name << ": " << who << " answered \"" << qsmf::to_string(got)
                                 << "\", the table expects \"" << qsmf::to_string(want) << "\"";
}

TEST_P(BadParams, EveryValidatorAnswersAsTheTableSays) {
  const ParamRow& r = GetParam();
  expect_status(qsmf::check(qsmf::Params<double>{r.F, r.alpha, r.T}), r.dbl, "check<double>", r);
  expect_status(qsmf::check(qsmf::Params<float>{float(r.F), float(r.alpha), float(r.T)}), r.flt,
                "check<float>", r);
  expect_status(qsmf::FixedFilter<qsmf::q16_16>::check({r.F, r.alpha, r.T}), r.q16_16,
                "FixedFilter<q16_16>::check", r);
  expect_status(qsmf::FixedFilter<qsmf::q8_24>::check({r.F, r.alpha, r.T}), r.q8_24,
                "FixedFilter<q8_24>::check", r);
  expect_status(qsmf::FixedFilter<qsmf::q24_8>::check({r.F, r.alpha, r.T}), r.q24_8,
                "FixedFilter<q24_8>::check", r);
}

// The message a refused row produces names the parameter (what the CLI and the node print).
TEST_P(BadParams, RefusalsNameTheParameter) {
  const ParamRow& r = GetParam();
  const Status s = qsmf::check(qsmf::Params<double>{r.F, r.alpha, r.T});
  const std::string msg = qsmf::to_string(s);
  switch (s) {
    case Status::bad_F: EXPECT_NE(msg.find('F'), std::string::npos) << msg; break;
    case Status::bad_alpha: EXPECT_NE(msg.find("alpha"), std::string::npos) << msg; break;
    case Status::bad_T: EXPECT_NE(msg.find('T'), std::string::npos) << msg; break;
    case Status::bad_range: EXPECT_NE(msg.find("F*T^2"), std::string::npos) << msg; break;
    default: EXPECT_EQ(s, Status::ok) << msg;
  }
}

// Extreme sample sequences: held at +max, alternating +-max every sample and every 1000 samples.
template <class R> std::vector<R> extreme_inputs(R m) {
  std::vector<R> v;
  for (int k = 0; k < 3000; ++k) v.push_back(m);
  for (int k = 0; k < 3000; ++k) v.push_back(k % 2 ? m : -m);
  for (int k = 0; k < 6000; ++k) v.push_back((k / 1000) % 2 ? m : -m);
  return v;
}

template <class R> void run_float_safety(const ParamRow& r) {
  const qsmf::Params<R> p{R(r.F), R(r.alpha), R(r.T)};
  if (qsmf::check(p) != Status::ok) return;
  qsmf::Filter<R> f{p};
  const R m = qsmf::max_sample<R>;
  size_t k = 0;
  for (const R u : extreme_inputs(m)) {
    f.step(u);
    ASSERT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative()))
        << r.name << " (" << (sizeof(R) == 4 ? "float" : "double")
        << "): check() accepted, but after " << k << " extreme samples x1 = " << f.value()
        << ", x2 = " << f.derivative() << " (see tests/fuzz/README.md, bugs found)";
    ++k;
  }
  EXPECT_EQ(f.rejected(), 0u);
}

// The fixed step clamps x1 and v to their bounds by construction (fixed_filter.hpp), so a bound
// check here could not fail. What can: the state keeps the algorithm's own rules on extreme
// input, namely |change of v| <= alpha*c per sample (the acceleration bound of (21)) and x1
// integrating v wherever it is not held at its bound; and held at +max from rest, the output
// has moved up.
template <class Qt> void run_fixed_safety(const ParamRow& r) {
  const qsmf::Params<double> p{r.F, r.alpha, r.T};
  if (qsmf::FixedFilter<Qt>::check(p) != Status::ok) return;
  qsmf::Filter<Qt> f{p};
  constexpr int G = qsmf::default_guard(Qt::frac_bits);
  const int64_t x1_max = int64_t(Qt::raw_max) * (int64_t(1) << G);
  const int64_t x1_min = int64_t(Qt::raw_min) * (int64_t(1) << G);
  size_t k = 0;
  for (const auto raw : extreme_inputs<typename Qt::raw_type>(Qt::raw_max)) {
    const qsmf::FixedState before = f.state();
    f.step(Qt::from_raw(raw == -Qt::raw_max ? Qt::raw_min : raw));
    const qsmf::FixedState& s = f.state();
    ASSERT_LE(std::llabs(int64_t(s.v) - int64_t(before.v)), int64_t(f.coeffs().ac))
        << r.name << ": v jumped by more than alpha*c at sample " << k;
    if (s.x1 != x1_max && s.x1 != x1_min) {
      ASSERT_EQ(s.x1 - before.x1, int64_t(s.v)) << r.name << ": x1 did not move by v at " << k;
    }
    if (++k == 3000) {
      ASSERT_GT(f.value().raw, 0) << r.name << ": 3000 samples at +max did not move it up";
    }
  }
}

TEST_P(BadParams, WhatAValidatorAcceptsTheStepSurvives) {
  const ParamRow& r = GetParam();
  run_float_safety<double>(r);
  run_float_safety<float>(r);
  run_fixed_safety<qsmf::q16_16>(r);
  run_fixed_safety<qsmf::q8_24>(r);
  run_fixed_safety<qsmf::q24_8>(r);
}

INSTANTIATE_TEST_SUITE_P(Table, BadParams, ::testing::ValuesIn(param_rows), row_name);

// ---- Comparators -----------------------------------------------------------------------------

struct ComparatorRow {
  const char* name;
  Status butterworth;  // ButterworthParams{cutoff = a, T}
  Status median;       // MedianParams{N = n, T}, capacity 21
  Status one_euro;     // OneEuroParams{min_cutoff = a, beta = b, d_cutoff = d, T}
  double a, b, d, T;
  uint32_t n;
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const ComparatorRow& r, std::ostream* os) { *os << r.name; }

const ComparatorRow comparator_rows[] = {
    {"sane", Status::ok, Status::ok, Status::ok, 20, 0.01, 1, 0.001, 5},
    {"cutoff_zero", Status::bad_cutoff, Status::ok, Status::bad_cutoff, 0, 0.01, 1, 0.001, 5},
    {"cutoff_negative", Status::bad_cutoff, Status::ok, Status::bad_cutoff, -20, 0.01, 1, 0.001, 5},
    {"cutoff_nan", Status::bad_cutoff, Status::ok, Status::bad_cutoff, nan, 0.01, 1, 0.001, 5},
    {"cutoff_at_nyquist", Status::bad_cutoff, Status::ok, Status::bad_cutoff, 500, 0.01, 1, 0.001,
     5},
    {"cutoff_above_nyquist", Status::bad_cutoff, Status::ok, Status::bad_cutoff, 1e6, 0.01, 1,
     0.001, 5},
    {"d_cutoff_at_nyquist", Status::ok, Status::ok, Status::bad_cutoff, 20, 0.01, 500, 0.001, 5},
    {"beta_negative", Status::ok, Status::ok, Status::bad_param, 20, -0.01, 1, 0.001, 5},
    {"beta_nan", Status::ok, Status::ok, Status::bad_param, 20, nan, 1, 0.001, 5},
    {"window_even", Status::ok, Status::bad_window, Status::ok, 20, 0.01, 1, 0.001, 4},
    {"window_zero", Status::ok, Status::bad_window, Status::ok, 20, 0.01, 1, 0.001, 0},
    {"window_above_capacity", Status::ok, Status::bad_window, Status::ok, 20, 0.01, 1, 0.001, 23},
    {"window_at_capacity", Status::ok, Status::ok, Status::ok, 20, 0.01, 1, 0.001, 21},
    {"T_zero", Status::bad_T, Status::bad_T, Status::bad_T, 20, 0.01, 1, 0, 5},
    {"T_negative", Status::bad_T, Status::bad_T, Status::bad_T, 20, 0.01, 1, -0.001, 5},
    {"T_nan", Status::bad_T, Status::bad_T, Status::bad_T, 20, 0.01, 1, nan, 5},
    {"T_inf", Status::bad_T, Status::bad_T, Status::bad_T, 20, 0.01, 1, inf, 5},
};

class BadComparatorParams : public ::testing::TestWithParam<ComparatorRow> {};

TEST_P(BadComparatorParams, ValidateAnswersAsTheTableSays) {
  const ComparatorRow& r = GetParam();
  const Status bw = qsmf::Butterworth<double>::check({r.a, r.T});
  EXPECT_EQ(int(bw), int(r.butterworth)) << "Butterworth: " << qsmf::to_string(bw);
  const Status bwq = qsmf::Butterworth<qsmf::q16_16>::check({r.a, r.T});
  EXPECT_EQ(int(bwq), int(r.butterworth)) << "Butterworth<q16_16>: " << qsmf::to_string(bwq);
  const Status md = qsmf::Median<double, 21>::check({r.n, r.T});
  EXPECT_EQ(int(md), int(r.median)) << "Median: " << qsmf::to_string(md);
  const Status oe = qsmf::check(qsmf::OneEuroParams<double>{r.a, r.b, r.d, r.T});
  EXPECT_EQ(int(oe), int(r.one_euro)) << "OneEuro: " << qsmf::to_string(oe);
}

INSTANTIATE_TEST_SUITE_P(Table, BadComparatorParams, ::testing::ValuesIn(comparator_rows),
                         [](const auto& i) { return std::string(i.param.name); });

// ---- The HAL channel: its setup refuses with a message naming what is wrong --------------------

struct ChannelRow {
  const char* name;
  double F, alpha, T;
  uint32_t counts_per_rev;
  const char* message_part;  // nullptr: setup succeeds
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const ChannelRow& r, std::ostream* os) { *os << r.name; }

const ChannelRow channel_rows[] = {
    {"sane", 200, 4, 0.001, 4096, nullptr},
    {"F_zero", 0, 4, 0.001, 4096, "F must be"},
    {"alpha_nan", 200, nan, 0.001, 4096, "alpha"},
    {"T_negative", 200, 4, -0.001, 4096, "T must be"},
    {"counts_per_rev_zero", 200, 4, 0.001, 0, "counts per revolution"},
    {"FT2_overflows_Q", 1e6, 4, 0.1, 4096, "fixed-point"},
};

class BadChannelConfig : public ::testing::TestWithParam<ChannelRow> {};

TEST_P(BadChannelConfig, SetupErrorNamesTheProblem) {
  const ChannelRow& r = GetParam();
  using Ch = qsmf::hal::Channel<qsmf::hal::EncoderCodec<qsmf::q16_16>>;
  Ch::Config c;
  c.params = {r.F, r.alpha, r.T};
  c.codec.T = r.T > 0 ? r.T : 0.001;  // the codec's own period check is a separate row
  c.codec.counts_per_rev = r.counts_per_rev;
  const Ch ch{c};
  if (r.message_part == nullptr) {
    EXPECT_TRUE(ch.ok()) << ch.setup_error();
  } else {
    ASSERT_FALSE(ch.ok());
    EXPECT_NE(std::string(ch.setup_error()).find(r.message_part), std::string::npos)
        << "setup_error() = \"" << ch.setup_error() << "\"";
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadChannelConfig, ::testing::ValuesIn(channel_rows),
                         [](const auto& i) { return std::string(i.param.name); });

}  // namespace
