// Bad input never corrupts the filter: rejected samples and periods, reset(), extreme but valid
// inputs, and the layout promises of the API. The table of bad parameters, for every validator
// (float, double, each fixed format), is tests/reliability/test_bad_params.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <type_traits>

#include "qsmf/qsmf.hpp"

namespace {

template <class R> bool same_bits(R a, R b) { return std::memcmp(&a, &b, sizeof(R)) == 0; }

template <class R> class BadInput : public ::testing::Test {};
using FloatTypes = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BadInput, FloatTypes);

// NaN, +-Inf and |u| > max/4 are refused: the state is unchanged bit for bit, the output holds the
// last value, rejected() counts them, and the filter afterwards behaves exactly as one that never
// saw them. |u| == max/4 itself is a valid sample.
TYPED_TEST(BadInput, NonFiniteAndHugeSamplesAreRejectedAndCounted) {
  using R = TypeParam;
  using L = std::numeric_limits<R>;
  const R M = qsmf::max_sample<R>;
  EXPECT_EQ(M, L::max() / R(4));
  const R bad[] = {L::quiet_NaN(),
                   -L::quiet_NaN(),
                   L::signaling_NaN(),
                   L::infinity(),
                   -L::infinity(),
                   std::nextafter(M, L::infinity()),
                   -std::nextafter(M, L::infinity()),
                   L::max(),
                   -L::max()};
  const qsmf::Params<R> p{R(200), R(4), R(0.001)};
  qsmf::Filter<R> f{p}, clean{p};
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  uint32_t expected_rejected = 0;
  for (int k = 0; k < 3000; ++k) {
    const R u = R(2.0 + noise(rng));
    ASSERT_TRUE(same_bits(f.step(u), clean.step(u)));
    if (k % 7 == 3) {
      for (const R b : bad) {
        const qsmf::State<R> before = f.state();
        const R held = f.value();
        const R y = f.step(b);
        ++expected_rejected;
        ASSERT_TRUE(same_bits(y, held)) << "output must hold on a rejected sample";
        ASSERT_TRUE(same_bits(f.state().x1, before.x1));
        ASSERT_TRUE(same_bits(f.state().v, before.v));
        ASSERT_EQ(f.rejected(), expected_rejected);
        ASSERT_FALSE(std::isnan(f.value()) || std::isnan(f.derivative()));
      }
    }
  }
  EXPECT_EQ(clean.rejected(), 0u);
  // The bound itself is accepted.
  qsmf::Filter<R> g{p};
  g.step(M);
  g.step(-M);
  EXPECT_EQ(g.rejected(), 0u);
  EXPECT_TRUE(std::isfinite(g.value()) && std::isfinite(g.derivative()));
}

// The counter saturates instead of wrapping to 0 (a wrapped counter would hide rejections).
TYPED_TEST(BadInput, RejectedCounterSaturates) {
  using R = TypeParam;
  qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
  qsmf::State<R> s{};
  s.rejected = 0xFFFFFFFEu;
  const qsmf::Coeffs<R> k{{R(200), R(4), R(0.001)}};
  qsmf::step(k, s, std::numeric_limits<R>::quiet_NaN());
  EXPECT_EQ(s.rejected, 0xFFFFFFFFu);
  qsmf::step(k, s, std::numeric_limits<R>::infinity());
  EXPECT_EQ(s.rejected, 0xFFFFFFFFu);
  qsmf::step(k, s, std::numeric_limits<R>::infinity(), R(0.001));
  EXPECT_EQ(s.rejected, 0xFFFFFFFFu);
  EXPECT_EQ(f.rejected(), 0u);
}

// A period that is not finite and > 0, or for which F dt^2 underflows to 0 or overflows, refuses
// the sample exactly as a NaN sample does.
TYPED_TEST(BadInput, InvalidPeriodIsRejected) {
  using R = TypeParam;
  using L = std::numeric_limits<R>;
  qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
  for (int k = 0; k < 50; ++k) f.step(R(1));
  const R bad_dt[] = {
      R(0),           -R(0),           R(-0.001), L::quiet_NaN(), L::infinity(),
      -L::infinity(), L::denorm_min(), L::min(),  L::max(),       std::sqrt(L::max())};
  uint32_t n = 0;
  for (const R dt : bad_dt) {
    const qsmf::State<R> before = f.state();
    const R y = f.step(R(0.5), dt);
    ++n;
    EXPECT_TRUE(same_bits(y, before.x1)) << "dt=" << dt;
    EXPECT_TRUE(same_bits(f.state().x1, before.x1) && same_bits(f.state().v, before.v)) << dt;
    EXPECT_EQ(f.rejected(), n) << "dt=" << dt;
  }
  // Found by the fuzz target: with F = max/2 a denormal dt has F dt^2 > 0 but 1/dt = Inf, which
  // would make x2 infinite; it is refused like the same T in check().
  qsmf::Filter<R> g{{L::max() / R(2), R(1), R(1e-20)}};
  EXPECT_EQ(qsmf::check(qsmf::Params<R>{L::max() / R(2), R(1), R(1e-20)}), qsmf::Status::ok);
  const R tiny_dt = L::denorm_min() * R(16);
  EXPECT_EQ(qsmf::check(qsmf::Params<R>{L::max() / R(2), R(1), tiny_dt}), qsmf::Status::bad_range);
  g.step(R(1), tiny_dt);
  EXPECT_EQ(g.rejected(), 1u);
  EXPECT_TRUE(std::isfinite(g.derivative()));
  // A valid odd period is accepted.
  f.step(R(0.5), R(0.0037));
  EXPECT_EQ(f.rejected(), n);
}

// Extreme but valid input held and alternated for many samples, with extreme but valid
// parameters (c = F T^2 up to the limit (alpha + 1) c = max/4, where c^2 overflows): the state
// stays finite (never NaN or Inf), bounded, and nothing is rejected.
TYPED_TEST(BadInput, ExtremeValidInputsKeepStateFinite) {
  using R = TypeParam;
  using L = std::numeric_limits<R>;
  const R M = qsmf::max_sample<R>;
  const qsmf::Params<R> params[] = {{R(200), R(4), R(0.001)},        {R(1), R(1), R(1)},
                                    {L::max() / R(16), R(1), R(1)},  {R(1e4), R(1e3), R(0.01)},
                                    {L::min() * R(1e6), R(1), R(1)}, {L::max() / R(8), R(1), R(1)},
                                    {L::max() / R(21), R(4), R(1)}};
  for (const auto& p : params) {
    ASSERT_EQ(qsmf::check(p), qsmf::Status::ok) << p.F;
    for (int pattern = 0; pattern < 4; ++pattern) {
      qsmf::Filter<R> f{p};
      for (int k = 0; k < 12000; ++k) {
        const R u = pattern == 0   ? M
                    : pattern == 1 ? (k % 2 ? M : -M)
                    : pattern == 2 ? ((k / 1000) % 2 ? M : -M)
                                   : ((k / 3) % 2 ? -M : R(0));
        f.step(u);
        ASSERT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative()))
            << "F=" << p.F << " pattern " << pattern << " k " << k << " x1=" << f.value()
            << " x2=" << f.derivative();
        // No runaway: the output stays within the input range widened by at most one more range
        // (ESDS, alpha = 1, can overshoot), which keeps d = x1 - u below max/2.
        ASSERT_LE(std::fabs(f.value()), R(2) * M)
            << "F=" << p.F << " pattern " << pattern << " k " << k;
      }
      EXPECT_EQ(f.rejected(), 0u);
    }
  }
}

// Found by the fuzz target (tests/fuzz/README.md): a huge reset velocity with a long period used
// to carry x1 past the largest float before the braking (alpha c per sample) could stop it.
TYPED_TEST(BadInput, HugeResetVelocityCannotOverflowTheState) {
  using R = TypeParam;
  const R M = qsmf::max_sample<R>;
  for (const R T : {R(3156), R(0.001), R(1)}) {
    for (const R x2 :
         {R(-4.69e32), std::numeric_limits<R>::max(), -std::numeric_limits<R>::max()}) {
      qsmf::Filter<R> f{{R(200), R(4), T}};
      ASSERT_EQ(qsmf::check(qsmf::Params<R>{R(200), R(4), T}), qsmf::Status::ok);
      f.reset(M, x2);
      for (int k = 0; k < 12000; ++k) {
        f.step((k / 1000) % 2 ? M : -M);
        ASSERT_TRUE(std::isfinite(f.value()) && std::isfinite(f.derivative()))
            << "T=" << T << " x2=" << x2 << " k=" << k << " x1=" << f.value();
      }
    }
  }
}

TEST(Status, EveryCodeHasItsOwnMessage) {
  using qsmf::Status;
  const Status all[] = {
      Status::ok,        Status::bad_F,          Status::bad_alpha,       Status::bad_T,
      Status::bad_range, Status::fixed_overflow, Status::fixed_resolution};
  for (size_t i = 0; i < std::size(all); ++i) {
    const std::string a = qsmf::to_string(all[i]);
    EXPECT_FALSE(a.empty());
    EXPECT_NE(a, "unknown status");
    for (size_t j = 0; j < i; ++j) EXPECT_NE(a, std::string(qsmf::to_string(all[j])));
  }
  EXPECT_NE(std::string(qsmf::to_string(Status::bad_F)).find('F'), std::string::npos);
  EXPECT_NE(std::string(qsmf::to_string(Status::bad_alpha)).find("alpha"), std::string::npos);
  EXPECT_STREQ(qsmf::to_string(static_cast<Status>(250)), "unknown status");
}

// reset(x1, x2) sets the state exactly; reset(u0) starts at u0 with zero derivative; values that
// would make the state invalid become 0; the rejected count is not cleared by reset.
TYPED_TEST(BadInput, Reset) {
  using R = TypeParam;
  using L = std::numeric_limits<R>;
  qsmf::Filter<R> f{{R(200), R(4), R(0.001)}};
  EXPECT_EQ(f.value(), R(0));
  EXPECT_EQ(f.derivative(), R(0));
  f.reset(R(3.25), R(-7.5));
  EXPECT_EQ(f.value(), R(3.25));
  EXPECT_EQ(f.derivative(), R(-7.5));
  f.reset(R(-1.5));
  EXPECT_EQ(f.value(), R(-1.5));
  EXPECT_EQ(f.derivative(), R(0));
  f.step(L::quiet_NaN());
  f.reset(L::quiet_NaN(), L::infinity());
  EXPECT_EQ(f.value(), R(0));
  EXPECT_EQ(f.derivative(), R(0));
  f.reset(std::nextafter(qsmf::max_sample<R>, L::infinity()), -L::infinity());
  EXPECT_EQ(f.value(), R(0));
  EXPECT_EQ(f.derivative(), R(0));
  // A finite but absurd velocity is limited to |x2 T| <= sqrt(c max_sample) (filter.hpp).
  f.reset(qsmf::max_sample<R>, L::max());
  EXPECT_EQ(f.value(), qsmf::max_sample<R>);
  const R lim = std::sqrt(f.coeffs().c) * std::sqrt(qsmf::max_sample<R>) / R(0.001);
  EXPECT_NEAR(double(f.derivative()), double(lim), 1e-5 * double(lim));
  f.reset(R(1), -L::max());
  EXPECT_NEAR(double(f.derivative()), -double(lim), 1e-5 * double(lim));
  f.reset(R(1), R(-1e6));  // an ordinary velocity is kept exactly
  EXPECT_EQ(f.derivative(), R(-1e6));
  EXPECT_EQ(f.rejected(), 1u);
  // After reset(u0) at the input's level the filter is settled: the output is u0 and stays.
  f.reset(R(2));
  for (int k = 0; k < 100; ++k) ASSERT_EQ(f.step(R(2)), R(2));
  EXPECT_EQ(f.derivative(), R(0));
}

// The layout promises: trivially copyable (memcpy-able into shared memory, no hidden pointers),
// the state is two samples and a counter.
static_assert(std::is_trivially_copyable_v<qsmf::Filter<float>>);
static_assert(std::is_trivially_copyable_v<qsmf::Filter<double>>);
static_assert(std::is_trivially_copyable_v<qsmf::State<float>>);
static_assert(std::is_trivially_copyable_v<qsmf::Coeffs<double>>);
static_assert(std::is_trivially_copyable_v<qsmf::Filter<qsmf::q16_16>>);
static_assert(std::is_trivially_copyable_v<qsmf::FixedState>);
static_assert(std::is_trivially_copyable_v<qsmf::FixedCoeffs<qsmf::q16_16>>);
static_assert(sizeof(qsmf::State<float>) <= 16);
static_assert(sizeof(qsmf::State<double>) <= 24);
static_assert(sizeof(qsmf::FixedState) <= 16);
static_assert(std::is_standard_layout_v<qsmf::State<float>>);

}  // namespace
