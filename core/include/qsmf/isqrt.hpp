#pragma once
// isqrt(a): floor(sqrt(a)) for any 64-bit unsigned a, and isqrt_nearest(a): sqrt(a) rounded to
// nearest: exact, integer-only (no FPU, no float helper), constexpr, and branch-light constant
// time: three 32-bit divisions and two 32x32->64 multiplies, or on Thumb-1 (Cortex-M0, no
// divide) one division, a 49-entry table and a three-step search. They are the fixed-point
// filter's inner cost, so they avoid the digit-by-digit loop (32 iterations of 64-bit shifts
// and compares, about 300 instructions on a Cortex-M3).
//
// Method
// ------
// 1. Normalise: n = a * 4^k with bit 63 or 62 set; then floor(sqrt(a)) = floor(sqrt(n)) >> k.
// 2. Split n = h * 2^32 + l. s1 = floor(sqrt(h)) for h in [2^30, 2^32): a linear seed
//    (0.625 h / 2^16 + 23800, within 4 % of sqrt(h)), two Newton steps y = (y + h/y) / 2 (after
//    which y is floor(sqrt(h)) or one more, checked for every h in the interval), one correction;
//    on Thumb-1 the table form below (isqrt_top_table) instead, the same floor.
// 3. One Karatsuba square-root step (P. Zimmermann, "Karatsuba Square Root", INRIA RR-3805,
//    1999) with base 2^16: with r1 = h - s1^2, q = floor((r1 * 2^16 + (l >> 16)) / (2 s1)) and
//    s = s1 * 2^16 + q, s is floor(sqrt(n)) or one more; a 64-bit square decides which.
//    q is computed as ((r1 << 15) + (l >> 17)) / s1, the same quotient (dropping half of the
//    numerator's last bit cannot cross a multiple of s1) in 32 bits: r1 <= 2 s1 < 2^17, so the
//    numerator is at most 131070 * 2^15 + 2^15 - 1 < 2^32.
// 4. isqrt_nearest rounds without another square where it can (see there).
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"

namespace qsmf {

namespace detail {

// floor(sqrt(h)) for 2^30 <= h < 2^32 (result in [2^15, 2^16)), with divisions.
constexpr uint32_t isqrt_top_divide(uint32_t h) {
  uint32_t y = (h >> 17) + (h >> 19) + 23800u;  // >= 2^15 + 2^13 + 23800 > 0
  y = (y + h / y) >> 1;
  y = (y + h / y) >> 1;
  if (y > 0xFFFFu) y = 0xFFFFu;  // so that y*y cannot wrap
  if (y * y > h) --y;
  return y;
}

// round(sqrt(j 2^26)) - 2^15 for j = 16 .. 64, computed (at compile time) by isqrt_top_divide.
struct SqrtSeeds {
  uint16_t at[49];
  constexpr SqrtSeeds() : at{} {
    for (uint32_t j = 16; j <= 64; ++j) {
      const uint64_t h = uint64_t(j) << 26;  // j = 64 is 2^32: its root 2^16 is exact
      uint32_t r = j == 64 ? 0x10000u : isqrt_top_divide(uint32_t(h));
      if (j < 64 && h - uint64_t(r) * r > r) ++r;  // to nearest
      at[j - 16] = uint16_t(r - 0x8000u);
    }
  }
};
inline constexpr SqrtSeeds sqrt_seeds{};

// The same without a division, for cores that have none (Thumb-1: __udivsi3 costs about 70
// instructions a call): the root is interpolated between the table's neighbours (index h >> 26,
// 16-bit fraction (h >> 10) & 0xFFFF; the slope is below 1009, so the product fits 32 bits),
// which is within [-1, +5] of the floor for every h in [2^30, 2^32) (checked exhaustively once
// when this was written; tests/core/test_isqrt.cpp checks every perfect square's neighbours and a
// stride of the interval), then three steps of a binary search over the 8 candidates settle it.
// The candidates stay <= 65535, so their squares fit 32 bits.
constexpr uint32_t isqrt_top_table(uint32_t h) {
  const uint32_t i = (h >> 26) - 16u;
  const uint32_t a = sqrt_seeds.at[i], b = sqrt_seeds.at[i + 1];
  const uint32_t y0 = 0x8000u + a + (((b - a) * ((h >> 10) & 0xFFFFu)) >> 16);
  uint32_t y = y0 - 1u <= 0xFFF8u ? y0 - 1u : 0xFFF8u;  // floor(sqrt(h)) in [y, y + 7]
  if ((y + 4u) * (y + 4u) <= h) y += 4u;
  if ((y + 2u) * (y + 2u) <= h) y += 2u;
  if ((y + 1u) * (y + 1u) <= h) y += 1u;
  return y;
}

constexpr uint32_t isqrt_top(uint32_t h) {
  if constexpr (thumb1) {
    return isqrt_top_table(h);
  } else {
    return isqrt_top_divide(h);
  }
}

}  // namespace detail

namespace detail {

// floor(sqrt(n)) for n with bit 63 or 62 set: steps 2 and 3.
constexpr uint32_t isqrt_normalised(uint64_t n) {
  const uint32_t h = uint32_t(n >> 32);
  const uint32_t l = uint32_t(n);
  const uint32_t s1 = isqrt_top(h);
  const uint32_t r1 = h - s1 * s1;
  const uint32_t q = ((r1 << 15) + (l >> 17)) / s1;  // <= 2^16
  const uint64_t s_up = (uint64_t(s1) << 16) + q;    // floor(sqrt(n)) or one more, <= 2^32
  uint32_t s = s_up > 0xFFFFFFFFu ? 0xFFFFFFFFu : uint32_t(s_up);
  if (mul_wide(s, s) > n) --s;
  return s;
}

}  // namespace detail

constexpr uint32_t isqrt(uint64_t a) {
  if (a == 0) return 0;
  const int k = __builtin_clzll(a) >> 1;
  return detail::isqrt_normalised(a << (2 * k)) >> k;
}

// round(sqrt(a)), the nearest integer to the root (never a tie: the root of an integer is an
// integer or irrational). With n = a 4^k normalised as in isqrt and s = floor(sqrt(n)):
// for k >= 1, round(sqrt(a)) = floor(sqrt(n) / 2^k + 1/2) = floor((s + 2^(k-1)) / 2^k), taken as
// ((s >> (k - 1)) + 1) >> 1 so that only the last carry needs a 33rd bit; for k = 0 it is s + 1
// exactly when n - s^2 > s, i.e. n > (s + 1/2)^2. Result <= 2^32.
constexpr uint64_t isqrt_nearest(uint64_t a) {
  if (a == 0) return 0;
  const int k = __builtin_clzll(a) >> 1;
  const uint64_t n = a << (2 * k);
  const uint32_t s = detail::isqrt_normalised(n);
  if (k != 0) return (uint64_t(s >> (k - 1)) + 1u) >> 1;
  return uint64_t(s) + (n - detail::mul_wide(s, s) > s ? 1u : 0u);
}

}  // namespace qsmf
