#pragma once
// FixedRate: division by T and multiplication by T in integers, for the fixed-point filter
// (FixedCoeffs) and the fixed-point comparators. A division by T becomes y * inv_T >> inv_T_shift
// and a multiplication x * T_raw >> T_shift (rounded to nearest), each factor an integer below
// Limit with as many bits as fit. Limit follows from what the factor multiplies: below 2^30 for a
// sample difference (|dy| <= 2^32, products below 2^62; the comparators), below 2^31 - 1 for the
// filter's int32 v (FixedCoeffs).
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"

namespace qsmf::detail {

// x * 2^shift for the largest shift in [min_shift, 62] that keeps it below Limit; ok = false if
// even min_shift does not (value is then what the search reached). Setup only (double).
struct Scaled {
  bool ok = false;
  uint32_t raw = 0;  // round(x * 2^shift)
  int8_t shift = 0;
  double value = 0;  // x * 2^shift before rounding
};
template <uint32_t Limit> constexpr Scaled scale_below(double x, int min_shift) {
  constexpr double lim = double(Limit);
  double y = x;
  int k = 0;
  while (k < 62 && y * 2.0 < lim) {
    y *= 2.0;
    ++k;
  }
  while (k > min_shift && y >= lim) {
    y *= 0.5;
    --k;
  }
  if (!(y < lim)) return Scaled{false, 0, int8_t(k), y};
  return Scaled{true, uint32_t(y + 0.5), int8_t(k), y};
}

template <uint32_t Limit, int MinInvShift> struct FixedRateOf {
  bool ok = false;         // false: T is not finite and > 0, or 1/T or T does not fit
  uint32_t inv_T = 0;      // round(2^inv_T_shift / T)
  uint32_t T_raw = 0;      // round(T * 2^T_shift)
  int8_t inv_T_shift = 0;  // MinInvShift..62
  int8_t T_shift = 0;      // 0..62

  // Setup in double; constexpr so that firmware builds it at compile time.
  constexpr explicit FixedRateOf(double T) {
    if (!(T > 0.0 && T <= 1.0e30)) return;
    const Scaled inv = scale_below<Limit>(1.0 / T, MinInvShift);
    if (!inv.ok || inv.value < 1.0) return;  // 1/T too large, or T > 2^62 s
    const Scaled t = scale_below<Limit>(T, 0);
    if (!t.ok) return;  // T >= Limit s
    inv_T = inv.raw;
    inv_T_shift = inv.shift;
    T_raw = t.raw;
    T_shift = t.shift;
    ok = true;
  }

  // dy / T rounded to nearest (ties up), |dy| * inv_T < 2^63.
  constexpr int64_t per_T(int64_t dy) const { return round_shr(dy * int64_t(inv_T), inv_T_shift); }
  // x * T rounded to nearest, |x| * T_raw < 2^63.
  constexpr int64_t times_T(int64_t x) const { return round_shr(x * int64_t(T_raw), T_shift); }
};

// The comparators' rate: factors below 2^30, shifts 0..62.
using FixedRate = FixedRateOf<uint32_t(1) << 30, 0>;

}  // namespace qsmf::detail
