#pragma once
// qsmf::Butterworth<R>, R = float or double: the 2nd-order Butterworth low-pass the paper compares
// against ("BWF"), designed by the bilinear transform with the cutoff pre-warped, so that the
// digital filter has exactly -3 dB at cutoff_hz.
//
// Design (the same as scipy.signal.butter(2, fc, fs=1/T)): K = tan(pi fc T), D = 1 + sqrt2 K + K^2,
//   b0 = b2 = K^2/D, b1 = 2 b0, a1 = 2 (K^2 - 1)/D, a2 = (1 - sqrt2 K + K^2)/D,
//   H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
// The design runs once, in double, in a constexpr function (no libm: tan is a series, see
// detail/setup_math.hpp).
//
// Structure: transposed direct form II, run on the input's increments. Because H(1) = 1,
// H = 1 + (1 - z^-1) G with G = (g0 + g1 z^-1)/A(z), so y = u + w, w = G (u(k) - u(k-1)), and G
// runs in TDF-II (states s1, s2). Why not TDF-II on u itself: its states hold about |u|, and
// their rounding (2^-24 |u| in float) reaches the output amplified by up to 1/A(1) = 1/(4 b0),
// which at a low cutoff is huge: float, fc = 0.2 Hz at 1 kHz, gave a 5 % DC error (1.18 for
// 1.25). Here the states hold only what the input changes, a constant input comes out exactly
// (the DC gain is 1 by construction, whatever the coefficients round to), and the step costs
// four multiplies and five adds, one multiply fewer than plain TDF-II.
// Fixed point: Butterworth<Q<Int, Frac>> in butterworth_fixed.hpp.
#include "qsmf/comparators/detail/setup_math.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R> struct ButterworthParams {
  static_assert(detail::is_floating<R>,
                "qsmf::ButterworthParams<R>: R must be float or double; "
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

// The same filter split as H(z) = 1 + (1 - z^-1) G(z), G = (g0 + g1 z^-1) / (1 + a1 z^-1 + a2 z^-2),
// possible because H(1) = 1: g0 = b0 - 1 = -(1 + sqrt2 K)/D, g1 = a2 - b2 = (1 - sqrt2 K)/D
// (closed forms, no cancellation).
struct IncrementCoeffs {
  double g0, g1, a1, a2;
};
constexpr IncrementCoeffs butterworth_increments(double fc, double T) {
  const double K = tan_half_open(pi * fc * T);
  const double K2 = K * K;
  const double D = 1.0 + sqrt2 * K + K2;
  return IncrementCoeffs{-(1.0 + sqrt2 * K) / D, (1.0 - sqrt2 * K) / D, 2.0 * (K2 - 1.0) / D,
                         (1.0 - sqrt2 * K + K2) / D};
}

// Domain of ButterworthParams, checked in double (NaN fails every comparison).
constexpr Status butterworth_domain(double fc, double T) {
  if (!(T > 0.0 && T <= 1.0e30)) return Status::bad_T;
  if (!(fc > 0.0 && fc * T < 0.5)) return Status::bad_cutoff;
  if (!(pi * fc * T > 1.0e-150)) return Status::bad_cutoff;  // K^2 would underflow to 0
  return Status::ok;
}

// Whether the coefficients as actually stored (rounded to R or to fixed point) still make this
// filter: the stability triangle of 1 + a1 z^-1 + a2 z^-2 (|a2| < 1, |a1| < 1 + a2), and
// A(1) = 1 + a1 + a2 within 10 % of the design's 4 b0. At a low cutoff A(1) ~ (2 pi fc T)^2 is
// tiny, rounding a1 and a2 changes it by a large factor (moving the cutoff and damping by about
// half that factor) and finally puts a pole outside the unit circle.
constexpr bool biquad_usable(double a1, double a2, double dc_design) {
  const double abs_a1 = a1 < 0.0 ? -a1 : a1;
  if (!(a2 < 1.0 && a2 > -1.0 && 1.0 + a2 - abs_a1 > 0.0)) return false;
  const double dc = (1.0 + a1) + a2;
  const double dev = dc > dc_design ? dc - dc_design : dc_design - dc;
  return dev <= 0.1 * dc_design;
}

}  // namespace detail

template <class R> constexpr Status check(const ButterworthParams<R>& p) {
  const Status s = detail::butterworth_domain(double(p.cutoff_hz), double(p.T));
  if (s != Status::ok) return s;
  const BiquadCoeffs<double> d = detail::butterworth_design(double(p.cutoff_hz), double(p.T));
  if (!detail::biquad_usable(double(R(d.a1)), double(R(d.a2)), 4.0 * d.b0))
    return Status::unstable_coeffs;
  return Status::ok;
}

template <class R> class Butterworth {
  static_assert(detail::is_floating<R>,
                "qsmf::Butterworth<R>: R must be float or double; for qsmf::Q<Int, Frac> samples "
                "include qsmf/comparators/butterworth_fixed.hpp");

 public:
  // Samples beyond +-max/16 are refused like NaN. Then |du| <= max/8, |w| = |y - u| <= 3 max/16
  // (|y| <= 2 max/16 covers the overshoot), and the states stay below
  // |g1| max/8 + (|a1| + |a2|) 3 max/16 <= 11 max/16: nothing in the step can overflow to Inf.
  static constexpr R max_sample = detail::float_limits<R>::max / R(16);

  using params_type = ButterworthParams<R>;

  // Starts at rest at zero. Params that check() refuses give an inert filter (status.hpp): its
  // sample bound is then -1, which every sample fails, so the output holds at 0 (the input would
  // otherwise reach it directly, y = u + w).
  constexpr explicit Butterworth(const ButterworthParams<R>& p) : status_(check(p)) {
    if (status_ != Status::ok) {
      max_u_ = R(-1);
      return;
    }
    const detail::IncrementCoeffs d =
        detail::butterworth_increments(double(p.cutoff_hz), double(p.T));
    g0_ = R(d.g0);
    g1_ = R(d.g1);
    a1_ = R(d.a1);
    a2_ = R(d.a2);
    T_ = p.T;
    inv_T_ = R(1.0 / double(p.T));
  }

  static constexpr Status check(const ButterworthParams<R>& p) { return qsmf::check(p); }

  constexpr R step(R u) {
    if (!detail::within(u, max_u_)) {  // NaN, +-Inf or out of range: hold the output, count
      if (!detail::within(u, max_sample)) detail::sat_inc(rejected_);  // not what inert holds
      return y_;
    }
    const R du = u - u_prev_;
    const R w = g0_ * du + s1_;
    s1_ = g1_ * du - a1_ * w + s2_;
    s2_ = -a2_ * w;
    u_prev_ = u;
    y_prev_ = y_;
    y_ = u + w;
    return y_;
  }

  constexpr R value() const { return y_; }
  // Backward difference of the output, (y(k) - y(k-1)) / T.
  constexpr R derivative() const { return (y_ - y_prev_) * inv_T_; }
  constexpr uint32_t rejected() const { return rejected_; }
  static constexpr uint32_t saturated() {
    return 0;
  }  // float states cannot saturate (see max_sample)

  // The state the filter would have if its input and its output had both been x1 - x2 T at the
  // previous sample and x1 now: value() == x1, derivative() == x2, and reset(u0) is the steady
  // state for a constant input u0 (all increment states 0). Non-finite values become 0.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;  // inert
    if (!detail::within(x1, max_sample)) x1 = R(0);
    R du = detail::within(x2, detail::float_limits<R>::max) ? x2 * T_ : R(0);
    if (!detail::within(du, max_sample) || !detail::within(x1 - du, max_sample)) du = R(0);
    // w(k) = w(k-1) = 0 and du(k) = x2 T: s2 = -a2 w(k) = 0, s1 = g1 du(k) - a1 w(k) + s2(k-1).
    s1_ = g1_ * du;
    s2_ = R(0);
    u_prev_ = x1;
    y_ = x1;
    y_prev_ = x1 - du;
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

  constexpr Status status() const { return status_; }
  // The stored filter as a direct-form biquad, H = 1 + (1 - z^-1) G: b0 = 1 + g0,
  // b1 = a1 + g1 - g0, b2 = a2 - g1 (for reports; the step never uses these). In double, so that
  // for float they are exact (a float b0 would lose the small b0 of a low cutoff entirely).
  constexpr BiquadCoeffs<double> coeffs() const {
    const double g0 = double(g0_), g1 = double(g1_), a1 = double(a1_), a2 = double(a2_);
    return BiquadCoeffs<double>{1.0 + g0, a1 + g1 - g0, a2 - g1, a1, a2};
  }
  constexpr detail::IncrementCoeffs increment_coeffs() const {
    return detail::IncrementCoeffs{double(g0_), double(g1_), double(a1_), double(a2_)};
  }

 private:
  Status status_;
  R max_u_ = max_sample;  // -1 when inert
  R g0_ = R(0);           // b0 - 1
  R g1_ = R(0);           // a2 - b2
  R a1_ = R(0);
  R a2_ = R(0);
  R T_ = R(1);
  R inv_T_ = R(1);
  R s1_ = R(0);
  R s2_ = R(0);
  R u_prev_ = R(0);
  R y_ = R(0);
  R y_prev_ = R(0);
  uint32_t rejected_ = 0;
};

}  // namespace qsmf
