#pragma once
// qsmf::Q<Int, Frac>: a signed fixed-point sample, value = raw / 2^Frac.
// Int is int32_t (64-bit intermediates in the filter) or int16_t. Conversions from double are
// constexpr so that firmware converts its constants at compile time and links no float helper.
#include <stdint.h>

namespace qsmf {

template <class Int, int Frac> struct Q {
  static_assert(
      sizeof(Int) == 4 || sizeof(Int) == 2,
      "qsmf::Q<Int, Frac>: Int must be int32_t or int16_t (the filter's intermediates are "
      "64-bit, which leaves headroom only for samples of at most 32 bits)");
  static_assert(Int(-1) < Int(0), "qsmf::Q<Int, Frac>: Int must be a signed integer type");
  static_assert(
      Frac >= 0 && Frac <= int(sizeof(Int) * 8) - 1,
      "qsmf::Q<Int, Frac>: Frac must be between 0 and the number of bits besides the sign "
      "(Q<int16_t, 15> is the [-1, 1) format, q1_15)");

  using raw_type = Int;
  static constexpr int frac_bits = Frac;
  static constexpr int bits = int(sizeof(Int) * 8);
  static constexpr Int raw_max = Int((uint32_t(1) << (bits - 1)) - 1u);
  static constexpr Int raw_min = Int(-raw_max - 1);

  Int raw;

  static constexpr Q from_raw(Int r) { return Q{r}; }

  // Round to nearest, saturate to the format's range; NaN becomes 0.
  static constexpr Q from_double(double x) {
    const double scaled = x * double(int64_t(1) << Frac);
    if (!(scaled == scaled)) return Q{0};
    if (scaled >= double(raw_max)) return Q{raw_max};
    if (scaled <= double(raw_min)) return Q{raw_min};
    const double r = scaled < 0 ? scaled - 0.5 : scaled + 0.5;
    return Q{Int(int64_t(r))};
  }
  constexpr double to_double() const { return double(raw) / double(int64_t(1) << Frac); }

  friend constexpr bool operator==(Q a, Q b) { return a.raw == b.raw; }
};

using q16_16 = Q<int32_t, 16>;  // +-32768 units, 15 micro-units LSB: encoder degrees, cm, m/s
using q8_24 = Q<int32_t, 24>;   // +-128 units, 60 nano-units LSB
using q24_8 = Q<int32_t, 8>;    // +-8.4 M units (raw encoder counts)
using q1_15 = Q<int16_t, 15>;   // +-1, for normalised 16-bit ADC samples

template <class T> constexpr bool is_q = false;
template <class Int, int Frac> constexpr bool is_q<Q<Int, Frac>> = true;

}  // namespace qsmf
