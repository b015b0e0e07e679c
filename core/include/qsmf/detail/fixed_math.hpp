#pragma once
// Integer helpers of the fixed-point code (fixed_filter.hpp, isqrt.hpp, the fixed comparators,
// fixed_rate.hpp) and of every saturating counter of the core and the HAL: one definition each.
#include <stdint.h>

namespace qsmf::detail {

// x limited to [lo, hi] (lo <= hi).
constexpr int64_t sat(int64_t x, int64_t lo, int64_t hi) { return x < lo ? lo : (x > hi ? hi : x); }

// x * 2^n for 0 <= n < 63, defined for negative x too (a left shift of a negative is not before
// C++20, and a multiply says what is meant).
constexpr int64_t shift_left(int64_t x, int n) { return x * (int64_t(1) << n); }

// x / 2^n rounded to nearest, ties up, for 0 <= n <= 62 (>> of a negative is arithmetic in C++20).
constexpr int64_t round_shr(int64_t x, int n) {
  return n == 0 ? x : (x + (int64_t(1) << (n - 1))) >> n;
}

// A counter that stops at 2^32 - 1 instead of wrapping, so that a count never looks smaller later.
constexpr void sat_inc(uint32_t& n) {
  if (n != 0xFFFFFFFFu) ++n;
}
constexpr uint32_t sat_add(uint32_t a, uint32_t b) {
  return a > 0xFFFFFFFFu - b ? 0xFFFFFFFFu : a + b;
}

// Thumb-1 cores (Cortex-M0/M0+/M1, ARMv6-M) have no 32x32->64 multiply, no divide and no clz:
// the compiler calls libgcc for each. The fixed-point step avoids the helpers there when an
// inline form is cheaper; on other targets the plain expression is one instruction.
#if defined(__ARM_ARCH_ISA_THUMB) && __ARM_ARCH_ISA_THUMB == 1
inline constexpr bool thumb1 = true;
#else
inline constexpr bool thumb1 = false;
#endif

// a * b as 64 bits from four 16 x 16 -> 32 products, for cores without a long multiply.
constexpr uint64_t mul_wide_by_halves(uint32_t a, uint32_t b) {
  const uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
  const uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
  const uint32_t mid = (ll >> 16) + (lh & 0xFFFFu) + (hl & 0xFFFFu);  // < 3 * 2^16
  const uint32_t lo = (mid << 16) | (ll & 0xFFFFu);
  const uint32_t hi = hh + (lh >> 16) + (hl >> 16) + (mid >> 16);
  return (uint64_t(hi) << 32) | lo;
}

// a * b as 64 bits: on Thumb-1 by halves (about 15 instructions) instead of __aeabi_lmul (about
// 45 with the call); elsewhere one instruction (umull, mul).
constexpr uint64_t mul_wide(uint32_t a, uint32_t b) {
  if constexpr (thumb1) {
    return mul_wide_by_halves(a, b);
  } else {
    return uint64_t(a) * b;
  }
}

// a * b mod 2^64 for a 32-bit a (the fixed step's 2c * |d|, which its bounds keep below 2^64).
constexpr uint64_t mul_32x64_by_halves(uint32_t a, uint64_t b) {
  return mul_wide_by_halves(a, uint32_t(b)) + (uint64_t(a * uint32_t(b >> 32)) << 32);
}
constexpr uint64_t mul_32x64(uint32_t a, uint64_t b) {
  if constexpr (thumb1) {
    return mul_32x64_by_halves(a, b);
  } else {
    return a * b;
  }
}

}  // namespace qsmf::detail
