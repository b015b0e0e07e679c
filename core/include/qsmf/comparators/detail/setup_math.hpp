#pragma once
// Trigonometry and constants for SETUP only (coefficient design in double), without <cmath>: the
// core must not link a hosted libm. Every function here is constexpr so that firmware can design
// its coefficients at compile time; no per-sample step calls anything in this file.
namespace qsmf::detail {

inline constexpr double pi = 3.14159265358979323846264338327950288;

// Taylor series of sin and cos on |x| <= pi/4. The terms fall below 2^-53 of the sum after
// about 10 of them there (x^21/21! < 1e-21 for x = 0.79), so 12 terms give full precision.
constexpr double sin_quarter(double x) {
  const double x2 = x * x;
  double term = x;
  double sum = x;
  for (int n = 1; n <= 12; ++n) {
    term *= -x2 / double((2 * n) * (2 * n + 1));
    sum += term;
  }
  return sum;
}

constexpr double cos_quarter(double x) {
  const double x2 = x * x;
  double term = 1.0;
  double sum = 1.0;
  for (int n = 1; n <= 12; ++n) {
    term *= -x2 / double((2 * n - 1) * (2 * n));
    sum += term;
  }
  return sum;
}

// tan(x) for 0 <= x < pi/2 (a pre-warped cutoff pi*fc*T always lies there once fc is below the
// Nyquist frequency). Above pi/4 the complementary angle keeps the series in its best range.
constexpr double tan_half_open(double x) {
  if (x <= pi / 4) return sin_quarter(x) / cos_quarter(x);
  const double y = pi / 2 - x;
  return cos_quarter(y) / sin_quarter(y);
}

}  // namespace qsmf::detail
