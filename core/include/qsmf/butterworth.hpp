#pragma once
// qsmf::Butterworth<R>, R = float or double: the 2nd-order Butterworth low-pass the paper compares
// against ("BWF"), designed by the bilinear transform with the cutoff pre-warped, so that the
// digital filter has exactly -3 dB at cutoff_hz, and run in transposed direct form II (two
// state variables, the form with the best float round-off for a single biquad).
//
// Design (the same as scipy.signal.butter(2, fc, fs=1/T)): K = tan(pi fc T), D = 1 + sqrt2 K + K^2,
//   b0 = b2 = K^2/D, b1 = 2 b0, a1 = 2 (K^2 - 1)/D, a2 = (1 - sqrt2 K + K^2)/D,
//   H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
// The design runs once, in double, in a constexpr function (no libm: tan is a series, see
// detail/setup_math.hpp); the per-sample step is five multiplies and four adds in R.
// Fixed point: Butterworth<Q<Int, Frac>> in butterworth_fixed.hpp.
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/detail/setup_math.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R> struct ButterworthParams {
  static_assert(detail::is_floating<R>, "qsmf::ButterworthParams<R>: R must be float or double; "
                                        "fixed-point Butterworth takes ButterworthParams<double>");
  R cutoff_hz;  // -3 dB frequency, 0 < cutoff_hz < 1/(2T)
  R T;          // sampling period in s
};

template <class R> struct BiquadCoeffs {
  R b0, b1, b2;  // numerator
  R a1, a2;      // denominator, a0 = 1
};

namespace detail {

inline constexpr double sqrt2 = 1.41421356237309504880168872420969808;

// The bilinear-transform design above, in double. fc and T must already be checked.
constexpr BiquadCoeffs<double> butterworth_design(double fc, double T) {
  const double K = tan_half_open(pi * fc * T);
  const double K2 = K * K;
  const double D = 1.0 + sqrt2 * K + K2;
  const double b0 = K2 / D;
  return BiquadCoeffs<double>{b0, 2.0 * b0, b0, 2.0 * (K2 - 1.0) / D, (1.0 - sqrt2 * K + K2) / D};
}

// Domain of ButterworthParams, checked in double (NaN fails every comparison).
constexpr Status butterworth_domain(double fc, double T) {
  if (!(T > 0.0 && T <= 1.0e30)) return Status::bad_T;
  if (!(fc > 0.0 && fc * T < 0.5)) return Status::bad_cutoff;
  if (!(pi * fc * T > 1.0e-150)) return Status::bad_cutoff;  // K^2 would underflow to 0
  return Status::ok;
}

// Stability triangle of 1 + a1 z^-1 + a2 z^-2 with the coefficients as actually stored (after
// rounding to R or to fixed point): |a2| < 1 and |a1| < 1 + a2. A very low cutoff puts the poles
// so close to z = 1 that rounding a1 to -2 pushes one outside the unit circle.
constexpr bool biquad_stable(double a1, double a2) {
  const double abs_a1 = a1 < 0.0 ? -a1 : a1;
  return a2 < 1.0 && a2 > -1.0 && 1.0 + a2 - abs_a1 > 0.0;
}

}  // namespace detail

template <class R> constexpr Status validate(const ButterworthParams<R>& p) {
  const Status s = detail::butterworth_domain(double(p.cutoff_hz), double(p.T));
  if (s != Status::ok) return s;
  const BiquadCoeffs<double> d = detail::butterworth_design(double(p.cutoff_hz), double(p.T));
  if (!detail::biquad_stable(double(R(d.a1)), double(R(d.a2)))) return Status::unstable_coeffs;
  return Status::ok;
}

template <class R> class Butterworth {
  static_assert(detail::is_floating<R>,
                "qsmf::Butterworth<R>: R must be float or double; for qsmf::Q<Int, Frac> samples "
                "include qsmf/butterworth_fixed.hpp");

 public:
  // Samples beyond +-max/16 are refused like NaN: the states then stay below
  // (|b1| + |b2| + 2 (|a1| + |a2|)) max/16 <= 9 max/16 (|y| <= 2 |u|max covers the overshoot),
  // so nothing in the step can overflow to infinity.
  static constexpr R max_sample = detail::float_limits<R>::max / R(16);

  // Starts at rest at zero. Params that fail validate() give a filter that passes its input
  // through unchanged (b0 = 1), and status() says why.
  constexpr explicit Butterworth(const ButterworthParams<R>& p) : status_(validate(p)) {
    if (status_ != Status::ok) return;
    const BiquadCoeffs<double> d = detail::butterworth_design(double(p.cutoff_hz), double(p.T));
    k_ = BiquadCoeffs<R>{R(d.b0), R(d.b1), R(d.b2), R(d.a1), R(d.a2)};
    T_ = p.T;
    inv_T_ = R(1.0 / double(p.T));
  }

  static constexpr Status validate(const ButterworthParams<R>& p) { return qsmf::validate(p); }

  constexpr R step(R u) {
    if (!detail::within(u, max_sample)) {  // NaN, +-Inf or out of range: hold the output, count
      if (rejected_ != 0xFFFFFFFFu) ++rejected_;
      return y_;
    }
    const R y = k_.b0 * u + s1_;
    s1_ = k_.b1 * u - k_.a1 * y + s2_;
    s2_ = k_.b2 * u - k_.a2 * y;
    y_prev_ = y_;
    y_ = y;
    return y;
  }

  constexpr R value() const { return y_; }
  // Backward difference of the output, (y(k) - y(k-1)) / T.
  constexpr R derivative() const { return (y_ - y_prev_) * inv_T_; }
  constexpr uint32_t rejected() const { return rejected_; }
  static constexpr uint32_t saturated() { return 0; }  // float states cannot saturate (see max_sample)

  // The state the filter would have if its input and its output had both been x1 - x2 T at the
  // previous sample and x1 now: value() == x1, derivative() == x2, and reset(u0, 0) is the
  // steady state for a constant input u0. Non-finite or out-of-range values become 0.
  constexpr void reset(R x1, R x2) {
    if (!detail::within(x1, max_sample)) x1 = R(0);
    R prev = x1 - (detail::within(x2, detail::float_limits<R>::max) ? x2 * T_ : R(0));
    if (!detail::within(prev, max_sample)) prev = x1;
    // s2(k) = b2 x(k) - a2 y(k); s1(k) = b1 x(k) - a1 y(k) + b2 x(k-1) - a2 y(k-1), x = y.
    s2_ = (k_.b2 - k_.a2) * x1;
    s1_ = (k_.b1 - k_.a1) * x1 + (k_.b2 - k_.a2) * prev;
    y_ = x1;
    y_prev_ = prev;
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

  constexpr Status status() const { return status_; }
  constexpr const BiquadCoeffs<R>& coeffs() const { return k_; }

 private:
  Status status_;
  BiquadCoeffs<R> k_{R(1), R(0), R(0), R(0), R(0)};
  R T_ = R(1);
  R inv_T_ = R(1);
  R s1_ = R(0);
  R s2_ = R(0);
  R y_ = R(0);
  R y_prev_ = R(0);
  uint32_t rejected_ = 0;
};

}  // namespace qsmf
