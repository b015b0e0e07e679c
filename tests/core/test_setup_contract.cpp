// The setup contract of qsmf/status.hpp, for every filter and comparator, float and fixed:
// X::params_type, a constexpr static X::check(p), X{p} and x.status() == X::check(p); and a
// refused filter is inert: whatever it is fed (ordinary, huge, NaN samples; reset(x1, x2)), its
// output and derivative are exactly 0, it counts only the samples its kind always refuses, and
// it saturates nothing. One list of kinds below, so a new filter kind added to the core without
// the contract fails to compile here.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "qsmf/bank.hpp"
#include "qsmf/comparators.hpp"
#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/gated_stage.hpp"
#include "qsmf/qsmf.hpp"
#include "qsmf/velocity_stage.hpp"

namespace {

using qsmf::Status;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

// One case per filter type: good params, refused params with the status check() must give, and
// how to make a sample of its number type from a double.
template <class X> struct Case;

template <class R> struct SlidingCase {
  using P = qsmf::Params<R>;
  static constexpr P good{R(200), R(4), R(0.001)};
  static std::vector<std::pair<P, Status>> bad() {
    return {{{R(0), R(4), R(0.001)}, Status::bad_F},
            {{R(nan), R(4), R(0.001)}, Status::bad_F},
            {{R(200), R(0.5), R(0.001)}, Status::bad_alpha},
            {{R(200), R(4), R(-1)}, Status::bad_T},
            {{R(200), R(4), R(inf)}, Status::bad_T}};
  }
};
template <class R> struct Case<qsmf::Filter<R>> : SlidingCase<R> {};
template <class R> struct Case<qsmf::EsdsEuler<R>> : SlidingCase<R> {};
template <class R> struct Case<qsmf::EsdsRk4<R>> : SlidingCase<R> {};

template <class Qt> struct FixedCase {
  using P = qsmf::Params<double>;
  static constexpr P good{200.0, 4.0, 0.001};
  static std::vector<std::pair<P, Status>> bad() {
    return {{{-1.0, 4.0, 0.001}, Status::bad_F},
            {{200.0, 4.0, nan}, Status::bad_T},
            {{1e-3, 4.0, 0.001}, Status::fixed_resolution},
            {{1e12, 4.0, 0.001}, Status::fixed_overflow}};
  }
};
template <> struct Case<qsmf::Filter<qsmf::q16_16>> : FixedCase<qsmf::q16_16> {};
template <> struct Case<qsmf::FixedFilter<qsmf::q8_24, 0>> : FixedCase<qsmf::q8_24> {};

template <class R> struct ButterworthCase {
  using P = qsmf::ButterworthParams<R>;
  static constexpr P good{R(10), R(0.001)};
  static std::vector<std::pair<P, Status>> bad() {
    std::vector<std::pair<P, Status>> rows = {{{R(600), R(0.001)}, Status::bad_cutoff},
                                              {{R(nan), R(0.001)}, Status::bad_cutoff},
                                              {{R(10), R(0)}, Status::bad_T}};
    if (std::is_same_v<R, float>) rows.push_back({{R(0.001), R(0.001)}, Status::unstable_coeffs});
    return rows;
  }
};
template <> struct Case<qsmf::Butterworth<float>> : ButterworthCase<float> {};
template <> struct Case<qsmf::Butterworth<double>> : ButterworthCase<double> {};
template <> struct Case<qsmf::Butterworth<qsmf::q16_16>> {
  using P = qsmf::ButterworthParams<double>;
  static constexpr P good{10.0, 0.001};
  static std::vector<std::pair<P, Status>> bad() {
    return {{{600.0, 0.001}, Status::bad_cutoff},
            {{10.0, -1.0}, Status::bad_T},
            {{10.0, 1e-10}, Status::fixed_overflow}};
  }
};

template <class R> struct MedianCase {
  using P = qsmf::MedianParams;
  static constexpr P good{5, 0.001};
  static std::vector<std::pair<P, Status>> bad() {
    return {{{4, 0.001}, Status::bad_window},
            {{0, 0.001}, Status::bad_window},
            {{9, 0.001}, Status::bad_window},  // above the capacity 7
            {{5, nan}, Status::bad_T}};
  }
};
template <> struct Case<qsmf::Median<double, 7>> : MedianCase<double> {};
template <> struct Case<qsmf::Median<qsmf::q16_16, 7>> : MedianCase<qsmf::q16_16> {};

template <class R> struct Case<qsmf::OneEuro<R>> {
  using P = qsmf::OneEuroParams<R>;
  static constexpr P good{R(1), R(0.01), R(1), R(0.001)};
  static std::vector<std::pair<P, Status>> bad() {
    return {{{R(0), R(0.01), R(1), R(0.001)}, Status::bad_cutoff},
            {{R(1), R(-1), R(1), R(0.001)}, Status::bad_param},
            {{R(1), R(0.01), R(600), R(0.001)}, Status::bad_cutoff},
            {{R(1), R(0.01), R(1), R(nan)}, Status::bad_T}};
  }
};

template <class R> struct Case<qsmf::KalmanCV<R>> {
  using P = qsmf::KalmanCVParams<R>;
  static constexpr P good = P::from_ratio(R(1000), R(0.001));
  static std::vector<std::pair<P, Status>> bad() {
    return {{P::from_ratio(R(-1), R(0.001)), Status::bad_param},
            {P::from_ratio(R(1e12), R(0.001)), Status::bad_param},
            {P::from_gains(R(1.5), R(0.1), R(0.001)), Status::bad_param},
            {P::from_ratio(R(1000), R(nan)), Status::bad_T}};
  }
};

template <class R> struct Case<qsmf::VelocityStage<R>> {
  using P = qsmf::VelocityStageParams<R>;
  static constexpr P good{{R(200), R(4), R(0.001)}, R(1000)};
  static std::vector<std::pair<P, Status>> bad() {
    return {{{{R(0), R(4), R(0.001)}, R(1000)}, Status::bad_F},
            {{{R(200), R(0.5), R(0.001)}, R(1000)}, Status::bad_alpha},
            {{{R(200), R(4), R(0.001)}, R(-1)}, Status::bad_param}};
  }
};

template <class R> struct Case<qsmf::GatedStage<R>> {
  using P = qsmf::GatedStageParams<R>;
  static constexpr P good{{R(200), R(4), R(0.001)}, R(1000), R(0.5)};
  static std::vector<std::pair<P, Status>> bad() {
    return {{{{R(0), R(4), R(0.001)}, R(1000), R(0.5)}, Status::bad_F},
            {{{R(200), R(0.5), R(0.001)}, R(1000), R(0.5)}, Status::bad_alpha},
            {{{R(200), R(4), R(0.001)}, R(-1), R(0.5)}, Status::bad_param},
            {{{R(200), R(4), R(0.001)}, R(1000), R(0)}, Status::bad_param},
            {{{R(200), R(4), R(0.001)}, R(1000), R(nan)}, Status::bad_param}};
  }
};

template <class V> V sample(double x) {
  if constexpr (qsmf::is_q<V>) {
    return V::from_double(x);
  } else {
    return V(x);
  }
}
template <class V> double to_double(V x) {
  if constexpr (qsmf::is_q<V>) {
    return x.to_double();
  } else {
    return double(x);
  }
}

template <class X> class SetupContract : public ::testing::Test {};
using Kinds =
    ::testing::Types<qsmf::Filter<float>, qsmf::Filter<double>, qsmf::Filter<qsmf::q16_16>,
                     qsmf::FixedFilter<qsmf::q8_24, 0>, qsmf::EsdsEuler<double>,
                     qsmf::EsdsRk4<float>, qsmf::Butterworth<float>, qsmf::Butterworth<double>,
                     qsmf::Butterworth<qsmf::q16_16>, qsmf::Median<double, 7>,
                     qsmf::Median<qsmf::q16_16, 7>, qsmf::OneEuro<float>, qsmf::OneEuro<double>,
                     qsmf::KalmanCV<float>, qsmf::KalmanCV<double>, qsmf::VelocityStage<float>,
                     qsmf::VelocityStage<double>, qsmf::GatedStage<float>,
                     qsmf::GatedStage<double>>;
TYPED_TEST_SUITE(SetupContract, Kinds);

// The sample type a filter steps: what value() returns.
template <class X> using SampleOf = decltype(std::declval<X>().value());

TYPED_TEST(SetupContract, CheckIsConstexprAndTheConstructorReportsIt) {
  using X = TypeParam;
  using C = Case<X>;
  static_assert(std::is_same_v<typename X::params_type, std::remove_const_t<decltype(C::good)>>);
  static_assert(X::check(C::good) == Status::ok, "check() runs in the compiler");
  constexpr X at_compile_time{C::good};
  static_assert(at_compile_time.status() == Status::ok);
  for (const auto& [p, want] : C::bad()) {
    EXPECT_EQ(X::check(p), want) << qsmf::to_string(want);
    EXPECT_EQ(X{p}.status(), want);
  }
}

TYPED_TEST(SetupContract, ARefusedFilterStaysAtZeroWhateverItIsFed) {
  using X = TypeParam;
  using V = SampleOf<X>;
  constexpr bool floating = !qsmf::is_q<V>;
  const std::vector<double> feed = {1.0,  -3.5, 250.0, 1e6,  -1e6, 0.25,
                                    1e30, nan,  inf,   -inf, 7.0,  7.0};
  for (const auto& [p, want] : Case<X>::bad()) {
    X f{p};
    X working{Case<X>::good};  // what a filter of this kind refuses anyway
    ASSERT_EQ(f.status(), want);
    for (size_t k = 0; k < feed.size(); ++k) {
      const double u = feed[k];
      if (!floating && !std::isfinite(u)) continue;  // a fixed-point sample is always a number
      if (!floating && std::abs(u) > 1e3) continue;  // and within its format
      if (k == 5) f.reset(sample<V>(5.0), sample<V>(2.0));  // ignored: the filter stays inert
      working.step(sample<V>(u));
      EXPECT_EQ(to_double(f.step(sample<V>(u))), 0.0) << qsmf::to_string(want) << ", sample " << k;
      EXPECT_EQ(to_double(f.value()), 0.0);
      EXPECT_EQ(to_double(f.derivative()), 0.0);
    }
    // It counts what a working filter of its kind refuses (NaN, +-Inf, beyond its bound),
    // nothing else; fixed point refuses no raw value. Nothing saturates.
    EXPECT_EQ(f.rejected(), working.rejected()) << qsmf::to_string(want);
    if (floating) {
      EXPECT_GE(working.rejected(), 3u);  // the feed's NaN and infinities
    }
    EXPECT_EQ(f.saturated(), 0u);
  }
}

// In the compiler too: a refused filter is a constant expression that stays at 0.
constexpr bool inert_in_constexpr() {
  qsmf::Filter<double> f{{-1.0, 4.0, 0.001}};
  f.step(3.0);
  f.reset(2.0, 1.0);
  f.step(3.0, 0.002);
  qsmf::Butterworth<qsmf::q16_16> b{{600.0, 0.001}};
  b.step(qsmf::q16_16::from_double(3.0));
  return f.value() == 0.0 && f.derivative() == 0.0 && b.value().raw == 0;
}
static_assert(inert_in_constexpr());

TEST(SetupContract, ABankOfRefusedParamsHasInertLanes) {
  qsmf::Bank<float, 8> bank{{200.0f, 0.5f, 0.001f}};
  EXPECT_EQ(bank.status(), Status::bad_alpha);
  EXPECT_EQ(decltype(bank)::check({200.0f, 0.5f, 0.001f}), Status::bad_alpha);
  bank.reset(3, 4.0f, 1.0f);
  float y[8];
  for (float u : {1.0f, -2.0f, 300.0f}) {
    bank.step_broadcast(u, y);
    for (size_t i = 0; i < 8; ++i) {
      EXPECT_EQ(y[i], 0.0f);
      EXPECT_EQ(bank.value(i), 0.0f);
      EXPECT_EQ(bank.derivative(i), 0.0f);
    }
  }
  // set() still tunes a lane from good params: the bank itself is not broken.
  ASSERT_EQ(bank.set(2, {200.0f, 4.0f, 0.001f}), Status::ok);
  bank.step_broadcast(1.0f, y);
  EXPECT_GT(y[2], 0.0f);
  EXPECT_EQ(y[1], 0.0f);
}

// step(u, dt) of an inert Filter: no refusal counted (its dt is not judged), output 0.
TEST(SetupContract, ARefusedFilterStepsOverAnyDtAtZero) {
  qsmf::Filter<double> f{{200.0, 4.0, -1.0}};
  for (double dt : {0.001, 0.0, -1.0, nan}) EXPECT_EQ(f.step(2.0, dt), 0.0);
  EXPECT_EQ(f.derivative(), 0.0);
  EXPECT_EQ(f.rejected(), 0u);
}

}  // namespace
