#pragma once
// qsmf::Filter<R>, R = float or double: algorithm (21) of Jin, Kikuuwe and Yamamoto,
// "A Realtime Quadratic Sliding Mode Filter for Removing Noise".
//
// The step uses the paper's equations multiplied through by T. With v = T*x2 and c = F*T^2:
//   v*  = sgn(d) * (c - sqrt(c^2 + 2c|d|)),           d = x1(k-1) - u(k)        (21a) * T
//   v'  = v - gsat(gsat(-alpha c, v, -c), v - v*, gsat(c, v, alpha c))          (21b) * T
//   x1 += v';  x2 = v' / T                                                      (21c)
// Mathematically identical to (21); it needs one square root, no division (1/T is kept) and the
// sqrt argument stays in the input's own units, so precision does not depend on F or T. Two
// deliberate differences from (21a) evaluated as written (see step_with): the root is taken as
// sqrt(2c) * sqrt(c/2 + |d|), which cannot overflow, and where |d| < 8 eps c, v* is taken as -d
// (its exact value to within eps^2 c) instead of a difference that rounds to 0, so the state
// reaches (u, 0) exactly instead of stalling a few ulps short.
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/gsat.hpp"
#include "qsmf/params.hpp"

namespace qsmf {

namespace detail {

// The numbers one step needs for a period T. Computed by this one function both for Coeffs and
// for step(u, dt), so that step(u, T) and step(u) see the same bits.
template <class R> struct PeriodTerms {
  R T;
  R c;        // F*T^2: the step's acceleration bound, in input units per sample^2
  R half_c;   // c/2
  R sqrt_2c;  // sqrt(2c): sqrt(c^2 + 2c|d|) = sqrt(2c) * sqrt(c/2 + |d|)
  R tiny;     // 8 eps c: below this |d|, v* = -d (see step_with)
  R ac;       // alpha*c
  R inv_T;    // 1/T
};

template <class R> constexpr PeriodTerms<R> period_terms(R F, R alpha, R T) {
  const R c = F * T * T;
  return PeriodTerms<R>{
      T, c, R(0.5) * c, sqrt(R(2) * c), c * R(8 * float_bits<R>::eps), alpha * c, R(1) / T};
}

}  // namespace detail

// What the step needs, derived once from Params. Shared by every channel with the same tuning.
template <class R> struct Coeffs : detail::PeriodTerms<R> {
  R F;
  R alpha;

  constexpr explicit Coeffs(const Params<R>& p)
      : detail::PeriodTerms<R>(detail::period_terms(p.F, p.alpha, p.T)), F(p.F), alpha(p.alpha) {}
};

// Per-channel state: the paper's x1 (filtered value) and x2 (filtered derivative, per second),
// plus a count of samples that were refused.
template <class R> struct State {
  R x1 = R(0);
  R x2 = R(0);
  uint32_t rejected = 0;  // saturates at 2^32 - 1
};

// Samples beyond +-max/4 are refused like NaN. With that margin, and (alpha + 1) c <= max/4
// (validate()), d = x1 - u, c/2 + |d| and x1 + v' stay finite whatever the input does.
template <class R> inline constexpr R max_sample = detail::max_sample_of<R>();

namespace detail {

template <class R> constexpr R refuse(State<R>& s) {  // hold the output, count the sample
  if (s.rejected != 0xFFFFFFFFu) ++s.rejected;
  return s.x1;
}

template <class R> constexpr R step_with(State<R>& s, const R u, const PeriodTerms<R>& k) {
  if (!within(u, max_sample<R>)) return refuse(s);  // NaN, +-Inf, or out of range
  const R d = s.x1 - u;
  const R ad = abs(d);
  // m = -|v*| <= 0. The root sqrt(c^2 + 2c|d|) is computed as sqrt(2c) * sqrt(c/2 + |d|): the
  // same value (within 2 eps), and c/2 + |d| stays finite where c^2 or 2c|d| would overflow.
  // The difference c - root carries an absolute rounding error of about 2 eps c, harmless while
  // |d| >> eps c, but it makes the last step of a settling stall: for |d| below ~eps c it is
  // exactly 0, so the state would stop short of u (by up to ~100 ulps when |u| ~ c; the paper's
  // (21a) as written does the same). Below 8 eps c the exact value is -|d| (1 - |d|/2c + ...) =
  // -|d| to within 32 eps^2 c, so take -|d|: a settling state then lands on (u, 0) exactly.
  // (The cancellation-free -2c|d| / (c + root) would also do, at the price of a division.)
  const R root = k.sqrt_2c * sqrt(k.half_c + ad);
  const R m = ad <= k.tiny ? -ad : k.c - root;
  // v* = sgn(d) m. At d = 0, m = -|d| = -0, so -m is 0 and one comparison does.
  const R vstar = d > R(0) ? m : -m;
  const R v = s.x2 * k.T;
  // The inner gsats of (21b): lo = gsat(-alpha c, v, -c), hi = gsat(c, v, alpha c). One of the
  // two is always its constant end (-c when v >= 0, c when v < 0), so only one is evaluated.
  const bool forward = v >= R(0);
  const R lo = forward ? -k.c : gsat(-k.ac, v, -k.c);
  const R hi = forward ? gsat(k.c, v, k.ac) : k.c;
  const R vn = v - gsat(lo, v - vstar, hi);
  s.x1 = s.x1 + vn;
  s.x2 = vn * k.inv_T;
  return s.x1;
}

}  // namespace detail

// One fixed-period step; the coefficients can be shared between channels.
template <class R> constexpr R step(const Coeffs<R>& k, State<R>& s, R u) {
  return detail::step_with(s, u, static_cast<const detail::PeriodTerms<R>&>(k));
}

// A step over dt seconds (from timestamps). dt == T gives the same bits as step(k, s, u): the
// period's terms come from the same function as in Coeffs. A dt that validate() would refuse as T
// (not finite and > 0, F dt^2 underflowing to 0, (alpha + 1) F dt^2 beyond max/4, 1/dt not
// finite) refuses the sample (counted in rejected), as a NaN sample does.
template <class R> constexpr R step(const Coeffs<R>& k, State<R>& s, R u, R dt) {
  if (!detail::period_in_range(k.F, k.alpha, dt)) return detail::refuse(s);
  return detail::step_with(s, u, detail::period_terms(k.F, k.alpha, dt));
}

template <class R> class Filter {
  static_assert(
      detail::is_floating<R>,
      "qsmf::Filter<R>: R must be float, double or a qsmf::Q<Int, Frac> fixed-point type");

 public:
  // Starts at rest at zero (x1 = x2 = 0), as in the paper. Params must pass validate().
  constexpr explicit Filter(const Params<R>& p) : k_(p) {}

  constexpr R step(R u) { return qsmf::step(k_, s_, u); }
  constexpr R step(R u, R dt) { return qsmf::step(k_, s_, u, dt); }

  constexpr R value() const { return s_.x1; }
  constexpr R derivative() const { return s_.x2; }
  constexpr uint32_t rejected() const { return s_.rejected; }
  static constexpr uint32_t saturated() { return 0; }  // float state cannot saturate

  // Sets the state. A non-finite or out-of-range x1 (|x1| > max_sample) or a non-finite x2 is
  // replaced by 0. A finite x2 is limited to |x2 T| <= sqrt(c max_sample), the speed at which the
  // filter's own braking (at least c per sample^2) still stops within max_sample/2: a larger one
  // could carry x1 past the largest float before the step brakes it. Far beyond any real signal
  // (F = 200, T = 1 ms: |x2| <= 9e154 in double, 1e20 in float).
  constexpr void reset(R x1, R x2) {
    s_.x1 = detail::within(x1, max_sample<R>) ? x1 : R(0);
    const R lim = detail::sqrt(k_.c) * detail::sqrt(max_sample<R>) * k_.inv_T;
    s_.x2 = !detail::within(x2, detail::float_limits<R>::max) ? R(0) : gsat(-lim, x2, lim);
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

  constexpr const Coeffs<R>& coeffs() const { return k_; }
  constexpr const State<R>& state() const { return s_; }

 private:
  Coeffs<R> k_;
  State<R> s_{};
};

}  // namespace qsmf
