#pragma once
// Scale<V>: y = x * factor for the three sample policies, so that the codecs and the Channel are
// written once. factor is a double given at setup; the per-frame path uses only V's arithmetic:
// float or double multiplication, or for qsmf::Q an integer multiply-shift.
//
// Scaling and overflow (Q<Int, Frac>)
// -----------------------------------
// The factor (physical units per input LSB, times 2^Frac for a Q output, or divided by 2^Frac for a
// Q input) is held as mult * 2^-shift with mult in [2^30, 2^31) (30 significant bits, relative
// error below 2^-30) and 0 <= shift <= 62. The input x is first clamped to +-(2^31 - 1), so
// |x * mult| < 2^62 fits an int64; the product is rounded to nearest by adding 2^(shift-1) before
// the arithmetic right shift (defined for negative values since C++20). Results beyond the target
// range saturate and report it. A factor >= 2^31 cannot be held and is refused at setup (ok()).
#include <stdint.h>

#include "qsmf/q.hpp"

namespace qsmf::hal {

struct IntScale {
  int64_t mult = 0;
  int shift = 0;
  bool ok = false;

  static constexpr IntScale from(double factor) {
    IntScale s;
    if (!(factor == factor)) return s;  // NaN
    const bool neg = factor < 0;
    double m = neg ? -factor : factor;
    if (!(m < 2147483648.0)) return s;  // too large (or infinite)
    if (m == 0) {
      s.ok = true;
      return s;
    }
    int sh = 0;
    while (m < 1073741824.0 && sh < 62) {
      m *= 2.0;
      ++sh;
    }
    if (m < 1.0) return s;  // below 2^-62: not representable
    s.mult = int64_t(m + 0.5);
    if (s.mult >= (int64_t(1) << 31)) {
      s.mult >>= 1;
      --sh;
    }  // rounding carried into bit 31
    if (neg) s.mult = -s.mult;
    s.shift = sh;
    s.ok = sh >= 0;
    return s;
  }

  // round(x * factor), not yet range-limited. x beyond +-(2^31 - 1) is clamped first (sat set).
  constexpr int64_t apply(int64_t x, bool& sat) const {
    constexpr int64_t lim = 0x7FFFFFFF;
    if (x > lim) {
      x = lim;
      sat = true;
    }
    if (x < -lim) {
      x = -lim;
      sat = true;
    }
    const int64_t p = x * mult;
    return shift == 0 ? p : (p + (int64_t(1) << (shift - 1))) >> shift;
  }
};

namespace detail {
constexpr int64_t clamp64(int64_t v, int64_t lo, int64_t hi, bool& sat) {
  if (v > hi) {
    sat = true;
    return hi;
  }
  if (v < lo) {
    sat = true;
    return lo;
  }
  return v;
}
// Round-to-nearest integer division by a positive divisor (ties away from zero). Only runs when
// frames were lost (the divisor is the number of periods), so its 64-bit division (a libgcc call
// on Cortex-M) is off the common path.
constexpr int64_t div_round(int64_t x, uint32_t d) {
  const int64_t dd = int64_t(d);
  return x >= 0 ? (x + dd / 2) / dd : -((-x + dd / 2) / dd);
}
}  // namespace detail

template <class V> struct Scale;

template <class R> struct FloatScale {
  R k = R(0);
  constexpr FloatScale() = default;
  constexpr explicit FloatScale(double factor) : k(R(factor)) {}
  constexpr bool ok() const { return true; }
  // x * factor / div, div >= 1.
  constexpr R from_int(int64_t x, uint32_t div, bool&) const {
    // int32 -> float is one instruction on an FPU; int64 -> float is a libgcc call (__aeabi_l2f).
    const bool small = x >= -0x7FFFFFFF - 1 && x <= 0x7FFFFFFF;
    const R y = (small ? R(int32_t(x)) : R(x)) * k;
    return div == 1u ? y : y / R(div);
  }
  // round(v * factor) clamped to [lo, hi]; NaN gives 0 and reports saturation.
  constexpr int32_t to_int(R v, int32_t lo, int32_t hi, bool& sat) const {
    const R y = v * k;
    if (!(y == y)) {
      sat = true;
      return 0;
    }
    if (y >= R(hi)) {
      if (y > R(hi)) sat = true;
      return hi;
    }
    if (y <= R(lo)) {
      if (y < R(lo)) sat = true;
      return lo;
    }
    return int32_t(y < R(0) ? y - R(0.5) : y + R(0.5));
  }
  static constexpr R to_real(R v) { return v; }
};
template <> struct Scale<float> : FloatScale<float> { using FloatScale<float>::FloatScale; };
template <> struct Scale<double> : FloatScale<double> { using FloatScale<double>::FloatScale; };

template <class Int, int Frac> struct Scale<Q<Int, Frac>> {
  using Qt = Q<Int, Frac>;
  IntScale s{};
  constexpr Scale() = default;
  // factor in physical units. Produces Q raw (x * factor * 2^Frac) in from_int and consumes Q raw
  // (raw * 2^-Frac * factor) in to_int: the two directions are built by from_input/for_output.
  static constexpr Scale for_input(double factor) {
    Scale r;
    r.s = IntScale::from(factor * double(int64_t(1) << Frac));
    return r;
  }
  static constexpr Scale for_output(double factor) {
    Scale r;
    r.s = IntScale::from(factor / double(int64_t(1) << Frac));
    return r;
  }
  constexpr bool ok() const { return s.ok; }
  constexpr Qt from_int(int64_t x, uint32_t div, bool& sat) const {
    int64_t raw = s.apply(x, sat);
    if (div != 1u) raw = detail::div_round(raw, div);
    return Qt::from_raw(Int(detail::clamp64(raw, Qt::raw_min, Qt::raw_max, sat)));
  }
  constexpr int32_t to_int(Qt v, int32_t lo, int32_t hi, bool& sat) const {
    return int32_t(detail::clamp64(s.apply(v.raw, sat), lo, hi, sat));
  }
  static constexpr double to_real(Qt v) { return v.to_double(); }
};

// Build a Scale in the right direction for any V: floats ignore the direction.
template <class V> constexpr Scale<V> input_scale(double factor) {
  if constexpr (is_q<V>)
    return Scale<V>::for_input(factor);
  else
    return Scale<V>(factor);
}
template <class V> constexpr Scale<V> output_scale_for(double factor) {
  if constexpr (is_q<V>)
    return Scale<V>::for_output(factor);
  else
    return Scale<V>(factor);
}

}  // namespace qsmf::hal
