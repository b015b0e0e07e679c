#pragma once
// isqrt(a): floor(sqrt(a)) for any 64-bit unsigned a: exact, integer-only (no FPU, no float
// helper), constexpr, and branch-light constant time: three 32-bit divisions, two 32x32->64
// multiplies. It is the fixed-point filter's inner cost, so it avoids the digit-by-digit loop
// (32 iterations of 64-bit shifts and compares, about 300 instructions on a Cortex-M3).
//
// Method
// ------
// 1. Normalise: n = a * 4^k with bit 63 or 62 set; then floor(sqrt(a)) = floor(sqrt(n)) >> k.
// 2. Split n = h * 2^32 + l. s1 = floor(sqrt(h)) for h in [2^30, 2^32): a linear seed
//    (0.625 h / 2^16 + 23800, within 4 % of sqrt(h)), two Newton steps y = (y + h/y) / 2 (after
//    which y is floor(sqrt(h)) or one more, checked for every h in the interval), one correction.
// 3. One Karatsuba square-root step (P. Zimmermann, "Karatsuba Square Root", INRIA RR-3805,
//    1999) with base 2^16: with r1 = h - s1^2, q = floor((r1 * 2^16 + (l >> 16)) / (2 s1)) and
//    s = s1 * 2^16 + q, s is floor(sqrt(n)) or one more; a 64-bit square decides which.
//    q is computed as ((r1 << 15) + (l >> 17)) / s1, the same quotient (dropping half of the
//    numerator's last bit cannot cross a multiple of s1) in 32 bits: r1 <= 2 s1 < 2^17, so the
//    numerator is at most 131070 * 2^15 + 2^15 - 1 < 2^32.
#include <stdint.h>

namespace qsmf {

namespace detail {

// floor(sqrt(h)) for 2^30 <= h < 2^32 (result in [2^15, 2^16)).
constexpr uint32_t isqrt_top(uint32_t h) {
  uint32_t y = (h >> 17) + (h >> 19) + 23800u;  // >= 2^15 + 2^13 + 23800 > 0
  y = (y + h / y) >> 1;
  y = (y + h / y) >> 1;
  if (y > 0xFFFFu) y = 0xFFFFu;  // so that y*y cannot wrap
  if (y * y > h) --y;
  return y;
}

}  // namespace detail

constexpr uint32_t isqrt(uint64_t a) {
  if (a == 0) return 0;
  const int k = __builtin_clzll(a) >> 1;
  const uint64_t n = a << (2 * k);
  const uint32_t h = uint32_t(n >> 32);
  const uint32_t l = uint32_t(n);
  const uint32_t s1 = detail::isqrt_top(h);
  const uint32_t r1 = h - s1 * s1;
  const uint32_t q = ((r1 << 15) + (l >> 17)) / s1;  // <= 2^16
  const uint64_t s_up = (uint64_t(s1) << 16) + q;    // floor(sqrt(n)) or one more, <= 2^32
  uint32_t s = s_up > 0xFFFFFFFFu ? 0xFFFFFFFFu : uint32_t(s_up);
  if (uint64_t(s) * s > n) --s;
  return s >> k;
}

}  // namespace qsmf
