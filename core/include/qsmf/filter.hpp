#pragma once
// qsmf::Filter<R>, R = float or double: algorithm (21) of Jin, Kikuuwe and Yamamoto,
// "A Realtime Quadratic Sliding Mode Filter for Removing Noise".
//
// The step uses the paper's equations multiplied through by T. With v = T*x2 and c = F*T^2:
//   v*  = sgn(d) * (c - sqrt(c^2 + 2c|d|)),           d = x1(k-1) - u(k)        (21a) * T
//   v'  = v - gsat(gsat(-alpha c, v, -c), v - v*, gsat(c, v, alpha c))          (21b) * T
//   x1 += v';  x2 = v' / T                                                      (21c)
// Mathematically identical to (21); it needs one square root, no division (1/T is kept) and the
// sqrt argument stays in the input's own units, so precision does not depend on F or T. One
// deliberate difference from (21a) evaluated as written: where |d| < 4 eps c, v* is taken as -d
// (its exact value to within eps^2 c) instead of a difference that rounds to 0, so the state
// reaches (u, 0) exactly instead of stalling a few ulps short (see step_with).
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/gsat.hpp"
#include "qsmf/params.hpp"

namespace qsmf {

// What the step needs, derived once from Params. Shared by every channel with the same tuning.
template <class R> struct Coeffs {
  R F;
  R alpha;
  R T;
  R c;      // F*T^2: the step's acceleration bound, in input units per sample^2
  R two_c;  // 2c
  R c2;     // c^2
  R ac;     // alpha*c
  R inv_T;  // 1/T

  constexpr explicit Coeffs(const Params<R>& p)
      : F(p.F), alpha(p.alpha), T(p.T), c(p.F * p.T * p.T), two_c(R(2) * c), c2(c * c),
        ac(p.alpha * c), inv_T(R(1) / p.T) {}
};

// Per-channel state: the paper's x1 (filtered value) and x2 (filtered derivative, per second),
// plus a count of samples that were refused.
template <class R> struct State {
  R x1 = R(0);
  R x2 = R(0);
  uint32_t rejected = 0;  // saturates at 2^32 - 1
};

// Samples beyond +-max/4 are refused like NaN: with that margin d = x1 - u and x1 + v' can never
// overflow to infinity, so the state stays finite whatever the input does.
template <class R> inline constexpr R max_sample = detail::float_limits<R>::max / R(4);

namespace detail {

template <class R>
constexpr R step_with(State<R>& s, const R u, const R T, const R c, const R two_c, const R c2,
                      const R ac, const R inv_T) {
  if (!within(u, max_sample<R>)) {  // NaN, +-Inf, or out of range: hold the output, count it
    if (s.rejected != 0xFFFFFFFFu) ++s.rejected;
    return s.x1;
  }
  const R d = s.x1 - u;
  const R ad = abs(d);
  // m = -|v*| <= 0. The difference c - sqrt(c^2 + 2c|d|) carries an absolute rounding error of
  // about 1.5 eps c, which is harmless while |d| >> eps c but makes the last step of a settling
  // stall: below |d| ~ eps c / 4 it is exactly 0, so the state would stop short of u (by up to
  // ~100 ulps when |u| ~ c; the paper's (21a) as written does the same). Below 4 eps c the exact
  // value is -|d| (1 - |d|/2c + ...) = -|d| to within 8 eps^2 c, so take -|d|: a settling state
  // then lands on (u, 0) exactly. (The cancellation-free -2c|d| / (c + sqrt(...)) would also do,
  // at the price of a division in every step.)
  R root = sqrt(c2 + two_c * ad);
  // c^2 + 2c|d| overflows only for extreme c and d (c > ~1e150 in double, ~1e17 in float, or a
  // huge c|d|). An infinite root would make v* infinite and drive the state off at full
  // acceleration, so take the root as sqrt(c) * sqrt(c + 2|d|), which is finite: |d| <= |x1| + |u|
  // stays far below max/2 (samples are at most max/4 and the state does not run away).
  if (!(root <= float_limits<R>::max)) root = sqrt(c) * sqrt(c + R(2) * ad);
  const R m = ad <= c * R(4 * float_bits<R>::eps) ? -ad : c - root;
  const R vstar = d < R(0) ? -m : (d > R(0) ? m : R(0));
  const R v = s.x2 * T;
  const R lo = gsat(-ac, v, -c);
  const R hi = gsat(c, v, ac);
  const R vn = v - gsat(lo, v - vstar, hi);
  s.x1 = s.x1 + vn;
  s.x2 = vn * inv_T;
  return s.x1;
}

}  // namespace detail

// One fixed-period step; the coefficients can be shared between channels.
template <class R> constexpr R step(const Coeffs<R>& k, State<R>& s, R u) {
  return detail::step_with(s, u, k.T, k.c, k.two_c, k.c2, k.ac, k.inv_T);
}

// A step over dt seconds (from timestamps). dt == T gives the same bits as step(k, s, u): c and
// 1/dt are then computed by the same expressions as in Coeffs. A dt that is not finite and > 0
// refuses the sample (counted in rejected), as a NaN sample does.
template <class R> constexpr R step(const Coeffs<R>& k, State<R>& s, R u, R dt) {
  if (!(dt > R(0) && dt <= detail::float_limits<R>::max)) {
    if (s.rejected != 0xFFFFFFFFu) ++s.rejected;
    return s.x1;
  }
  const R c = k.F * dt * dt;
  const R inv_dt = R(1) / dt;
  if (!(c > R(0) && c <= detail::float_limits<R>::max)) {
    if (s.rejected != 0xFFFFFFFFu) ++s.rejected;
    return s.x1;
  }
  return detail::step_with(s, u, dt, c, R(2) * c, c * c, k.alpha * c, inv_dt);
}

template <class R> class Filter {
  static_assert(detail::is_floating<R>,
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

  // Sets the state; a non-finite or out-of-range value is replaced by 0 so the state stays valid.
  constexpr void reset(R x1, R x2) {
    s_.x1 = detail::within(x1, max_sample<R>) ? x1 : R(0);
    s_.x2 = detail::within(x2, detail::float_limits<R>::max) ? x2 : R(0);
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

  constexpr const Coeffs<R>& coeffs() const { return k_; }
  constexpr const State<R>& state() const { return s_; }

 private:
  Coeffs<R> k_;
  State<R> s_{};
};

}  // namespace qsmf
