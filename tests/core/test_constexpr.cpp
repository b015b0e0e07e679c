// Everything that can be constexpr is: parameters, validation, coefficients and the step itself,
// float, double and fixed point. The static_asserts below run the filter inside the compiler.
#include <gtest/gtest.h>

#include <array>

#include "qsmf/qsmf.hpp"

namespace {

template <class R, size_t N> constexpr std::array<R, N> run_steps(R u, qsmf::Params<R> p) {
  qsmf::Filter<R> f{p};
  std::array<R, N> out{};
  for (size_t k = 0; k < N; ++k) out[k] = f.step(k % 50 == 7 ? R(3) * u : u);  // with an impulse
  return out;
}

constexpr qsmf::Params<double> kP{200.0, 4.0, 0.001};
static_assert(qsmf::check(kP) == qsmf::Status::ok);
static_assert(qsmf::check(qsmf::Params<double>{0.0, 4.0, 0.001}) == qsmf::Status::bad_F);
static_assert(qsmf::check(qsmf::Params<float>{200.0f, 0.5f, 0.001f}) == qsmf::Status::bad_alpha);

// A unit step from rest settles on (1, 0) exactly, at compile time.
constexpr double settled_after(int n) {
  qsmf::Filter<double> f{kP};
  for (int k = 0; k < n; ++k) f.step(1.0);
  return f.value() == 1.0 && f.derivative() == 0.0 ? 1.0 : 0.0;
}
static_assert(settled_after(200) == 1.0, "constexpr step: a unit step settles at (1, 0)");
static_assert(settled_after(100) == 0.0, "constexpr step: not yet settled halfway");

// A rejected sample at compile time: counted, output held.
constexpr bool rejects_nan() {
  qsmf::Filter<float> f{{200.0f, 4.0f, 0.001f}};
  f.step(1.0f);
  const float held = f.value();
  const float y = f.step(__builtin_nanf(""));
  return y == held && f.rejected() == 1u;
}
static_assert(rejects_nan());

// Fixed point at compile time: coefficients (firmware builds them this way, no double at run time)
// and steps; a step to 1.0 from rest lands on it exactly.
constexpr qsmf::FixedCoeffs<qsmf::q16_16> kFixed{kP};
static_assert(kFixed.status() == qsmf::Status::ok);
static_assert(kFixed.c > 16);
constexpr bool fixed_settles() {
  qsmf::Filter<qsmf::q16_16> f{kP};
  const auto one = qsmf::q16_16::from_double(1.0);
  for (int k = 0; k < 300; ++k) f.step(one);
  return f.value() == one && f.derivative().raw == 0;
}
static_assert(fixed_settles());
static_assert(qsmf::isqrt(0xFFFFFFFFFFFFFFFFull) == 0xFFFFFFFFu);
static_assert(qsmf::isqrt(1000000) == 1000);
static_assert(qsmf::q16_16::from_double(-1.5).raw == -98304);

// The compile-time trajectory is the run-time one, bit for bit (the constexpr square root is
// correctly rounded like the hardware instruction).
TEST(Constexpr, CompileTimeStepsEqualRunTimeSteps) {
  constexpr auto ct_double = run_steps<double, 400>(0.75, kP);
  constexpr auto ct_float = run_steps<float, 400>(0.75f, {200.0f, 4.0f, 0.001f});
  volatile double u = 0.75;  // keep the run-time copy from being folded
  const auto rt_double = run_steps<double, 400>(u, kP);
  const auto rt_float = run_steps<float, 400>(float(u), {200.0f, 4.0f, 0.001f});
  for (size_t k = 0; k < 400; ++k) {
    ASSERT_EQ(ct_double[k], rt_double[k]) << k;
    ASSERT_EQ(ct_float[k], rt_float[k]) << k;
  }
}

}  // namespace
