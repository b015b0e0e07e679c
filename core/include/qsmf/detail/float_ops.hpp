#pragma once
// Float helpers the core needs without <cmath>: the hosted libm must not be linked into firmware,
// and GCC's __builtin_sqrtf at plain -O2 keeps a call to sqrtf for errno on negative input.
namespace qsmf::detail {

template <class R> struct float_limits;
template <> struct float_limits<float> { static constexpr float max = 3.40282347e+38f; };
template <> struct float_limits<double> { static constexpr double max = 1.7976931348623157e+308; };

template <class R> constexpr bool is_floating = false;
template <> inline constexpr bool is_floating<float> =
    true;  // inline: one definition across TUs (clang)
template <> inline constexpr bool is_floating<double> = true;

// |x| as one instruction (vabs.f32, andps), constexpr, no libm: __builtin_fabs is always inline.
constexpr float abs(float x) { return __builtin_fabsf(x); }
constexpr double abs(double x) { return __builtin_fabs(x); }

// True for finite x with |x| <= lim; false for NaN (every comparison with NaN is false) and ±Inf.
template <class R> constexpr bool within(R x, R lim) { return abs(x) <= lim; }

template <class R> struct float_bits;
template <> struct float_bits<float> {
  static constexpr float eps = 1.1920928955078125e-7f;  // 2^-23
  static constexpr float split = 4097.0f;               // 2^12 + 1 (Veltkamp)
};
template <> struct float_bits<double> {
  static constexpr double eps = 2.220446049250313e-16;  // 2^-52
  static constexpr double split = 134217729.0;          // 2^27 + 1
};

// sign of (r + h)^2 - x, computed exactly for r in [1, 2), x in [1, 4), |h| = eps/2 or 0.
// r*r = p + e exactly (Dekker); p - x is exact (Sterbenz), r*2h and h^2 are powers-of-two scalings.
template <class R> constexpr int square_vs(R r, R h, R x) {
  const R p = r * r;
  const R t = float_bits<R>::split * r;
  const R hi = t - (t - r);
  const R lo = r - hi;
  const R e = ((hi * hi - p) + R(2) * hi * lo) + lo * lo;
  const R sum = (((p - x) + R(2) * r * h) + e) + h * h;
  return sum > R(0) ? 1 : (sum < R(0) ? -1 : 0);
}

// Correctly rounded square root for constant evaluation only, so that a step evaluated at compile
// time gives the same bits as the hardware instruction at run time. x is scaled by powers of 4
// into [1, 4), Newton gets within an ulp, and the result is moved to the neighbour whose rounding
// interval holds sqrt(x), decided by the exact sign test above (sqrt never lands on a midpoint).
template <class R> constexpr R constexpr_sqrt(R x) {
  if (!(x > R(0))) return R(0);
  if (!(x <= float_limits<R>::max)) return x;
  R scale = R(1);
  while (x >= R(4)) {
    x *= R(0.25);
    scale *= R(2);
  }
  while (x < R(1)) {
    x *= R(4);
    scale *= R(0.5);
  }
  R r = (R(1) + x) / R(2);
  for (int i = 0; i < 8; ++i) r = (r + x / r) / R(2);
  const R ulp = float_bits<R>::eps;
  if (r >= R(2)) r = R(2) - ulp;
  if (r < R(1)) r = R(1);
  while (r + ulp < R(2) && square_vs(r, ulp / R(2), x) < 0) r += ulp;
  while (r > R(1) && square_vs(r, -ulp / R(2), x) > 0) r -= ulp;
  return r * scale;
}

// Square root of x >= 0 (the caller guarantees it): one hardware instruction where there is one.
// (AArch64 first: clang defines __ARM_FP there too, and the 32-bit Arm form does not assemble.)
constexpr float sqrt(float x) {
  if (__builtin_is_constant_evaluated()) return constexpr_sqrt(x);
#if defined(__aarch64__)
  float r;
  asm("fsqrt %s0, %s1" : "=w"(r) : "w"(x));
  return r;
#elif defined(__ARM_FP) && (__ARM_FP & 4)
  float r;
  asm("vsqrt.f32 %0, %1" : "=t"(r) : "t"(x));
  return r;
#elif defined(__SSE__)
  float r;
  asm("sqrtss %1, %0" : "=x"(r) : "x"(x));
  return r;
#else
  return __builtin_sqrtf(x);  // no FPU: soft-float sqrtf from the toolchain's libm
#endif
}

constexpr double sqrt(double x) {
  if (__builtin_is_constant_evaluated()) return constexpr_sqrt(x);
#if defined(__aarch64__)
  double r;
  asm("fsqrt %d0, %d1" : "=w"(r) : "w"(x));
  return r;
#elif defined(__ARM_FP) && (__ARM_FP & 8)
  double r;
  asm("vsqrt.f64 %P0, %P1" : "=w"(r) : "w"(x));
  return r;
#elif defined(__SSE2__)
  double r;
  asm("sqrtsd %1, %0" : "=x"(r) : "x"(x));
  return r;
#else
  return __builtin_sqrt(x);   // no double-precision FPU (e.g. Cortex-M4F): libm's soft sqrt
#endif
}

}  // namespace qsmf::detail
