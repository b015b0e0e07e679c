#pragma once
// isqrt(a): floor(sqrt(a)) for any 64-bit unsigned a, exact, integer-only (no FPU, no libgcc
// float helper), constant time up to the position of a's leading bit.
#include <stdint.h>

namespace qsmf {

constexpr uint32_t isqrt(uint64_t a) {
  if (a == 0) return 0;
  // Digit-by-digit (restoring) square root, two bits of a per result bit. Start at the even bit
  // position at or below a's leading one, so small arguments cost few iterations.
  const int top = 63 - __builtin_clzll(a);
  uint64_t bit = uint64_t(1) << (top & ~1);
  uint64_t rem = a;
  uint64_t res = 0;
  while (bit != 0) {
    const uint64_t trial = res + bit;
    if (rem >= trial) {
      rem -= trial;
      res = (res >> 1) + bit;
    } else {
      res >>= 1;
    }
    bit >>= 2;
  }
  return uint32_t(res);
}

}  // namespace qsmf
