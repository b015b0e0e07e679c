#pragma once
// qsmf::Butterworth<Q<Int, Frac>>: the 2nd-order Butterworth low-pass of butterworth.hpp in
// integer arithmetic (no FPU, no float helper in the step), for Q samples of at most 32 bits.
// Transposed direct form II with full error feedback: the output is the exact response of the
// Q3.29 coefficients rounded to the nearest LSB (within 1/2 LSB plus a drift below 2^-29 LSB
// times the sum of |h| of 1/A(z)), with no dead band and no limit cycle around a constant input.
//
// Scaling and overflow
// --------------------
// Coefficients are Q3.29 in int32 (C = 29 fraction bits, range +-4): all five lie in (-2, 2], so
// two integer bits suffice; one more bit than that is spent so that the 64-bit states provably
// cannot overflow (with Q2.30 the bound below would be 3 * 2^62). They are rounded from the
// double design at setup, except b1, which is set to 2^29 + a1 + a2 - b0 - b2 so that the DC gain
// is exactly 1 in integers: a constant input then comes out exactly.
// Samples x and outputs y are the raw integers (|x|, |y| <= 2^31). The states s1, s2 are int64
// at scale Frac + 29 and are never rounded:
//   |s2| = |b2 x - a2 y|           <= 2^29 * 2^31 + 2^29 * 2^31             = 2^61
//   |s1| = |b1 x - a1 y + s2|      <= 2 (2^30 + 2) 2^31 + 2^61               < 3.01 * 2^61
//   |acc| = |b0 x + s1 + f|        <= 2^60 + 3.01 * 2^61 + 2^31              < 7.1 * 2^60 < 2^63
// (|b0|, |b2|, |a2| <= 2^29 and |b1|, |a1| <= 2^30 + 2 in raw units, rounding included).
// The output is y = round(acc / 2^29) (ties up) and e = acc - y 2^29, |e| <= 2^28, is what the
// rounding dropped. Feeding y back instead of acc loses -a1 e(k-1) - a2 e(k-2); the step adds
// exactly that back, f = floor(-(a1 e(k-1) + a2 e(k-2)) / 2^29), |a1 e| + |a2 e| < 2^59, |f| < 2^31.
// So acc follows the unquantized recursion except for the floor of f (< 1 unit of 2^-29 LSB per
// step). Plain output rounding instead has a dead band of about 1/(8 b0) LSB around a constant
// input (hundreds of LSB at fc = 1 Hz, T = 1 ms), first-order error feedback 40 LSB of noise there.
// The output saturates to the Int range (counted in saturated(); e is cleared then, so the
// filter carries on from the saturated output as saturating arithmetic does).
// Everything is in int64 with explicit saturation, so there is no undefined behaviour.
#include <stdint.h>

#include "qsmf/comparators/butterworth.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/fixed_rate.hpp"
#include "qsmf/q.hpp"

namespace qsmf {

template <class Int, int Frac> class Butterworth<Q<Int, Frac>> {
 public:
  using sample_type = Q<Int, Frac>;
  static constexpr int coeff_frac = 29;

  // Setup in double, constexpr: build the filter at compile time in firmware
  // (constexpr qsmf::Butterworth<qsmf::q16_16> f{{10.0, 0.001}};) and no double arithmetic
  // reaches the binary. Params that check() refuses give an inert filter (status.hpp): every
  // coefficient 0, so the output stays 0.
  using params_type = ButterworthParams<double>;

  constexpr explicit Butterworth(const ButterworthParams<double>& p)
      : status_(check(p)), rate_(p.T) {
    if (status_ != Status::ok) return;
    k_ = quantize(detail::butterworth_design(p.cutoff_hz, p.T));
  }

  // Domain, stability of the Q3.29 coefficients, and 1/T and T representable for derivative()
  // and reset(x1, x2).
  static constexpr Status check(const ButterworthParams<double>& p) {
    const Status s = detail::butterworth_domain(p.cutoff_hz, p.T);
    if (s != Status::ok) return s;
    if (!detail::FixedRate(p.T).ok) return Status::fixed_overflow;
    const BiquadCoeffs<int32_t> q = quantize(detail::butterworth_design(p.cutoff_hz, p.T));
    const int64_t one = int64_t(1) << coeff_frac;
    const double scale = double(one);
    if (!detail::biquad_usable(double(q.a1) / scale, double(q.a2) / scale,
                               4.0 * detail::butterworth_design(p.cutoff_hz, p.T).b0))
      return Status::unstable_coeffs;
    return Status::ok;
  }

  constexpr sample_type step(sample_type u) {
    const int64_t x = u.raw;
    // >> of a negative int64 is an arithmetic shift (floor) in C++20.
    const int64_t f = -(int64_t(k_.a1) * e1_ + int64_t(k_.a2) * e2_) >> coeff_frac;
    const int64_t acc = int64_t(k_.b0) * x + s1_ + f;
    int64_t y = (acc + (int64_t(1) << (coeff_frac - 1))) >> coeff_frac;
    int64_t e = acc - y * (int64_t(1) << coeff_frac);
    if (y > sample_type::raw_max || y < sample_type::raw_min) {
      y = detail::sat(y, sample_type::raw_min, sample_type::raw_max);
      e = 0;
      detail::sat_inc(saturated_);
    }
    s1_ = int64_t(k_.b1) * x - int64_t(k_.a1) * y + s2_;
    s2_ = int64_t(k_.b2) * x - int64_t(k_.a2) * y;
    e2_ = e1_;
    e1_ = int32_t(e);
    y_prev_ = y_;
    y_ = Int(y);
    return sample_type::from_raw(y_);
  }

  constexpr sample_type value() const { return sample_type::from_raw(y_); }
  // Backward difference (y(k) - y(k-1)) / T, rounded to nearest, saturated to the format.
  constexpr sample_type derivative() const {
    const int64_t d = rate_.per_T(int64_t(y_) - int64_t(y_prev_));
    return sample_type::from_raw(Int(detail::sat(d, sample_type::raw_min, sample_type::raw_max)));
  }
  static constexpr uint32_t rejected() { return 0; }  // every raw value is a valid sample
  constexpr uint32_t saturated() const { return saturated_; }

  // As Butterworth<R>::reset: input and output both x1 - x2 T at the previous sample, x1 now.
  constexpr void reset(sample_type x1, sample_type x2) {
    if (status_ != Status::ok) return;  // inert
    const int64_t y = x1.raw;
    const int64_t prev =
        detail::sat(y - rate_.times_T(x2.raw), sample_type::raw_min, sample_type::raw_max);
    const int64_t c2 = int64_t(k_.b2) - int64_t(k_.a2);
    s2_ = c2 * y;
    s1_ = (int64_t(k_.b1) - int64_t(k_.a1)) * y + c2 * prev;
    e1_ = 0;
    e2_ = 0;
    y_ = Int(y);
    y_prev_ = Int(prev);
  }
  constexpr void reset(sample_type u0) { reset(u0, sample_type::from_raw(0)); }

  constexpr Status status() const { return status_; }
  constexpr const BiquadCoeffs<int32_t>& coeffs() const { return k_; }  // Q3.29

 private:
  static constexpr int32_t round_q29(double c) {
    const double s = c * double(int64_t(1) << coeff_frac);
    return int32_t(s < 0 ? s - 0.5 : s + 0.5);
  }
  static constexpr BiquadCoeffs<int32_t> quantize(const BiquadCoeffs<double>& d) {
    const int32_t b0 = round_q29(d.b0);
    const int32_t a1 = round_q29(d.a1);
    const int32_t a2 = round_q29(d.a2);
    const int32_t b1 = int32_t((int64_t(1) << coeff_frac) + a1 + a2 - 2 * int64_t(b0));
    return BiquadCoeffs<int32_t>{b0, b1, b0, a1, a2};
  }

  Status status_;
  detail::FixedRate rate_;
  BiquadCoeffs<int32_t> k_{0, 0, 0, 0, 0};  // all 0 when inert
  int64_t s1_ = 0;
  int64_t s2_ = 0;
  int32_t e1_ = 0;  // rounding remainders of the last two outputs, |e| <= 2^28
  int32_t e2_ = 0;
  Int y_ = 0;
  Int y_prev_ = 0;
  uint32_t saturated_ = 0;
};

}  // namespace qsmf
