#pragma once
// Float helpers the core needs without <cmath>: the hosted libm must not be linked into firmware,
// and GCC's __builtin_sqrtf at plain -O2 keeps a call to sqrtf for errno on negative input.
namespace qsmf::detail {

template <class R> struct float_limits;
template <> struct float_limits<float> {
  static constexpr float max = 3.40282347e+38f;
};
template <> struct float_limits<double> {
  static constexpr double max = 1.7976931348623157e+308;
};

template <class R> constexpr bool is_floating = false;
template <> constexpr bool is_floating<float> = true;
template <> constexpr bool is_floating<double> = true;

template <class R> constexpr R abs(R x) { return x < R(0) ? -x : x; }

// True for finite x with |x| <= lim; false for NaN (every comparison with NaN is false) and ±Inf.
template <class R> constexpr bool within(R x, R lim) { return abs(x) <= lim; }

// Newton iteration, only for constant evaluation (setup computed at compile time).
template <class R> constexpr R constexpr_sqrt(R x) {
  if (!(x > R(0))) return R(0);
  if (!(x <= float_limits<R>::max)) return x;
  R r = x < R(1) ? R(1) : x;
  for (int i = 0; i < 2000; ++i) {
    R n = (r + x / r) / R(2);
    if (!(n < r)) break;
    r = n;
  }
  return r;
}

// Square root of x >= 0 (the caller guarantees it): one hardware instruction where there is one.
constexpr float sqrt(float x) {
  if (__builtin_is_constant_evaluated()) return constexpr_sqrt(x);
#if defined(__ARM_FP) && (__ARM_FP & 4)
  float r;
  asm("vsqrt.f32 %0, %1" : "=t"(r) : "t"(x));
  return r;
#elif defined(__SSE__)
  float r;
  asm("sqrtss %1, %0" : "=x"(r) : "x"(x));
  return r;
#elif defined(__aarch64__)
  float r;
  asm("fsqrt %s0, %s1" : "=w"(r) : "w"(x));
  return r;
#else
  return __builtin_sqrtf(x);  // no FPU: soft-float sqrtf from the toolchain's libm
#endif
}

constexpr double sqrt(double x) {
  if (__builtin_is_constant_evaluated()) return constexpr_sqrt(x);
#if defined(__ARM_FP) && (__ARM_FP & 8)
  double r;
  asm("vsqrt.f64 %P0, %P1" : "=w"(r) : "w"(x));
  return r;
#elif defined(__SSE2__)
  double r;
  asm("sqrtsd %1, %0" : "=x"(r) : "x"(x));
  return r;
#elif defined(__aarch64__)
  double r;
  asm("fsqrt %d0, %d1" : "=w"(r) : "w"(x));
  return r;
#else
  return __builtin_sqrt(x);  // no double-precision FPU (e.g. Cortex-M4F): libm's soft sqrt
#endif
}

}  // namespace qsmf::detail
