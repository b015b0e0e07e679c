#pragma once
// FixedRate: division by T and multiplication by T for fixed-point comparators, in integers.
// A backward-difference derivative dy/T becomes dy * inv_T >> inv_T_shift, and the previous
// output a reset(x1, x2) implies, x1 - x2*T, uses x2 * T_raw >> T_shift. Both factors are kept
// below 2^30 so that a product with a sample difference (|dy| <= 2^32) stays below 2^62.
#include <stdint.h>

namespace qsmf::detail {

struct FixedRate {
  bool ok = false;         // false: T is not finite and > 0, or 1/T or T does not fit
  uint32_t inv_T = 0;      // round(2^inv_T_shift / T)
  uint32_t T_raw = 0;      // round(T * 2^T_shift)
  int8_t inv_T_shift = 0;  // 0..62
  int8_t T_shift = 0;      // 0..62

  // Setup in double; constexpr so that firmware builds it at compile time.
  constexpr explicit FixedRate(double T) {
    if (!(T > 0.0 && T <= 1.0e30)) return;
    constexpr double lim = double(uint32_t(1) << 30);
    int k = 0;
    double inv = 1.0 / T;
    while (k < 62 && inv * 2.0 < lim) {
      inv *= 2.0;
      ++k;
    }
    if (!(inv < lim) || inv < 1.0) return;  // 1/T >= 2^30 per second, or T > 2^30 s
    int kt = 0;
    double t = T;
    while (kt < 62 && t * 2.0 < lim) {
      t *= 2.0;
      ++kt;
    }
    if (!(t < lim)) return;  // T >= 2^30 s
    inv_T = uint32_t(inv + 0.5);
    inv_T_shift = int8_t(k);
    T_raw = uint32_t(t + 0.5);
    T_shift = int8_t(kt);
    ok = true;
  }

  // dy / T rounded to nearest (ties up), |dy| <= 2^32.
  constexpr int64_t per_T(int64_t dy) const { return round_shr(dy * int64_t(inv_T), inv_T_shift); }
  // x * T rounded to nearest, |x| <= 2^32.
  constexpr int64_t times_T(int64_t x) const { return round_shr(x * int64_t(T_raw), T_shift); }

  static constexpr int64_t round_shr(int64_t x, int n) {
    return n == 0 ? x
                  : (x + (int64_t(1) << (n - 1))) >> n;  // >> of a negative is arithmetic in C++20
  }
};

constexpr int64_t clamp64(int64_t x, int64_t lo, int64_t hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

}  // namespace qsmf::detail
