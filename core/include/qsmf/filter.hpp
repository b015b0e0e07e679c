#pragma once
// qsmf::Filter<R>, R = float or double: algorithm (21) of Jin, Kikuuwe and Yamamoto,
// "A Realtime Quadratic Sliding Mode Filter for Removing Noise".
//
// The step uses the paper's equations multiplied through by T. With v = T*x2 (the derivative in
// input units per sample, which is what the state keeps) and c = F*T^2:
//   v*  = sgn(d) * (c - sqrt(c^2 + 2c|d|)),           d = x1(k-1) - u(k)        (21a) * T
//   v'  = v - gsat(gsat(-alpha c, v, -c), v - v*, gsat(c, v, alpha c))          (21b) * T
//   x1 += v';  x2 = v' / T                                                      (21c)
// Mathematically identical to (21); it needs one square root, no division and the sqrt argument
// stays in the input's own units, so precision does not depend on F or T. Deliberate differences
// from (21) evaluated as written (see next_v and step_with): the root is taken as
// sqrt(2c) * sqrt(c/2 + |d|), which cannot overflow; where |d| < 8 eps c, v* is taken as -d (its
// exact value to within eps^2 c) instead of a difference that rounds to 0, so the state reaches
// (u, 0) exactly instead of stalling a few ulps short; and (21b) is evaluated as a clamp of v*
// itself, with one rounding instead of three, decided by the sign of d first (fewer compares).
#include "qsmf/detail/fixed_math.hpp"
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
// (A value-initialised PeriodTerms, all 0, is the inert filter's: see Coeffs.)

template <class R> constexpr PeriodTerms<R> period_terms(R F, R alpha, R T) {
  const R c = F * T * T;
  return PeriodTerms<R>{
      T, c, R(0.5) * c, sqrt(R(2) * c), c * R(8 * float_bits<R>::eps), alpha * c, R(1) / T};
}

}  // namespace detail

// What the step needs, derived once from Params. Shared by every channel with the same tuning.
// Params that check() refuses give inert coefficients (status.hpp): every term 0. With c = 0 the
// step's v* is 0 and its clamp [v - c, v + ac] is [0, 0] from rest, so the state stays (0, 0)
// whatever the samples, and nothing is computed from a NaN or an Inf parameter.
// The refusal's Status is kept in alpha, as -code (alpha >= 1 whenever the params are good, and
// the step reads only ac): a field of its own made the struct one word longer, and GCC then no
// longer kept a copied filter's state in registers (callgrind, the Python module's loop: 39.5 ->
// 42.3 instructions per sample).
template <class R> struct Coeffs : detail::PeriodTerms<R> {
  R F;
  R alpha;

  constexpr explicit Coeffs(const Params<R>& p) : Coeffs(p, check(p)) {}

  constexpr Status status() const { return alpha >= R(1) ? Status::ok : Status(uint8_t(-alpha)); }

 private:
  constexpr Coeffs(const Params<R>& p, Status s)
      : detail::PeriodTerms<R>(s == Status::ok ? detail::period_terms(p.F, p.alpha, p.T)
                                               : detail::PeriodTerms<R>{}),
        F(s == Status::ok ? p.F : R(0)),
        alpha(s == Status::ok ? p.alpha : -R(uint8_t(s))) {}
};

// Per-channel state: the paper's x1 (filtered value) and v = T*x2 (its derivative in input units
// per sample period T; derivative(k, s) gives x2 in units per second), plus a count of samples
// that were refused. The step works in v, so x2 = v/T is computed only when it is read.
template <class R> struct State {
  R x1 = R(0);
  R v = R(0);
  uint32_t rejected = 0;  // saturates at 2^32 - 1
};

// Samples beyond +-max/4 are refused like NaN. With that margin, and (alpha + 1) c <= max/4
// (check()), d = x1 - u, c/2 + |d| and x1 + v' stay finite whatever the input does.
template <class R> inline constexpr R max_sample = detail::max_sample_of<R>();

namespace detail {

template <class R> constexpr R refuse(State<R>& s) {  // hold the output, count the sample
  sat_inc(s.rejected);
  return s.x1;
}

// The magnitude term of (21a) * T: m = -|v*| = c - sqrt(c^2 + 2c|d|) <= 0 from ad = |d| and
// s = sqrt(c/2 + |d|), for V = R or a vector of R (bank.hpp): both must give the same bits, so
// both use this one expression and only the square root's instruction differs.
// The root sqrt(c^2 + 2c|d|) is computed as sqrt(2c) * sqrt(c/2 + |d|): the same value (within
// 2 eps), and c/2 + |d| stays finite where c^2 or 2c|d| would overflow. The difference c - root
// carries an absolute rounding error of about 2 eps c, harmless while |d| >> eps c, but it makes
// the last step of a settling stall: for |d| below ~eps c it is exactly 0, so the state would stop
// short of u (by up to ~100 ulps when |u| ~ c; the paper's (21a) as written does the same). Below
// 8 eps c the exact value is -|d| (1 - |d|/2c + ...) = -|d| to within 32 eps^2 c, so take -|d|: a
// settling state then lands on (u, 0) exactly. Above it, root > c where c is a normal number (the
// roundings are below 3 eps c), so m < 0 there; m = -0 only at d = 0.
template <class V, class K> constexpr V neg_vstar_magnitude(V ad, V s, const K& k) {
  return ad <= k.tiny ? -ad : k.c - k.sqrt_2c * s;
}

// min and max in the operand order of x86's minps/maxps (the second operand when the compare is
// false), so that a vector compiles each to one instruction. min(hi, max(lo, z)) is gsat(lo, z,
// hi) exactly, signed zeros included, whenever lo <= hi: if z > hi then max(lo, z) = z and
// hi < z; otherwise max(lo, z) <= hi and min returns it.
template <class V> constexpr V min_of(V x, V y) { return x < y ? x : y; }
template <class V> constexpr V max_of(V x, V y) { return x > y ? x : y; }

// (21b) * T: the new v from v* = sgn(d) * (-m), the old v and c, ac = alpha c. As written,
// v' = v - gsat(lo, v - v*, hi) with lo = gsat(-ac, v, -c), hi = gsat(c, v, ac); this is the
// same value as the clamp gsat(v - hi, v*, v - lo) of v* itself, which rounds once (v - hi or
// v - lo) instead of three times and is two subtractions shorter on the step's critical path.
// Which bound can act follows from the sign of d (v* < 0 when d > 0, v* >= +0 otherwise):
//   d > 0, v > c:   v - hi = v - min(v, ac) >= 0 > v*, so the lower bound acts whatever v* is
//                   (braking from faster than c: by ac, but not past v = 0);
//   d > 0, v <= c:  hi = c, and v - lo is v + c, 0 or v + ac; only v + ac can lie below v* < 0;
//   d <= 0:         the mirror image (v* = 0 - m >= +0, v < -c, then v - c and v - ac).
// The cases cost a Cortex-M4F 3 or 4 compares instead of 6, and gsat's branches let an x86 core
// run ahead of the square root when a bound acts (a select of min/max would wait for it). The
// result is never -0: each candidate is a sum or difference (+0 when it cancels), m (never -0
// when d > 0) or 0 - m.
template <class V, class K> constexpr V next_v(V d, V m, V v, const K& k) {
  return d > V{} ? (v > k.c ? v - min_of(v, k.ac) : gsat(v - k.c, m, v + k.ac))
                 : (v < -k.c ? v - max_of(v, -k.ac) : gsat(v - k.ac, V{} - m, v + k.c));
}

// next_v for a vector of lanes, where every branch costs its full price: one case, no select.
// The d <= 0 case is the d > 0 case of the mirrored state w = -v (v* = -m there, so -v* = m
// again), negated back; negate_unless(d, x) is d > 0 ? x : -x (a sign flip). In the d > 0 case,
// v - min(v, ac) for v > c and v - c otherwise are both w - max(c, min(w, ac)); for v > c that
// lower bound is >= +0 while m <= 0 (root >= c: see neg_vstar_magnitude; checked over 23 million
// (c, |d|) pairs, c from subnormal to max/20, in tests/core/test_bank.cpp), so the clamp returns it
// as next_v's branch does. With round-to-nearest every candidate of the mirror is the negation
// of next_v's (fl(-a - b) = -fl(a + b); min and max pick the negated operand), so the two
// differ at most in the sign of a zero, and "+ 0" (-0 + 0 = +0, x + 0 = x otherwise) removes
// that: the same bits as next_v, whose result is never -0.
template <class V, class K, class NegateUnless>
constexpr V next_v_mirrored(V d, V m, V v, const K& k, NegateUnless negate_unless) {
  const V w = negate_unless(d, v);
  const V vn = min_of(w + k.ac, max_of(w - max_of(k.c, min_of(w, k.ac)), m));
  return negate_unless(d, vn) + V{};
}

// Check = false is the step of a sample already checked (|u| <= max_sample<R>), for the velocity
// stage, which checks its samples against a narrower range once for both of its filters.
template <class R, bool Check = true>
constexpr R step_with(State<R>& s, const R u, const PeriodTerms<R>& k) {
  if constexpr (Check) {
    if (!within(u, max_sample<R>)) return refuse(s);  // NaN, +-Inf, or out of range
  }
  const R d = s.x1 - u;
  const R ad = abs(d);
  const R vn = next_v(d, neg_vstar_magnitude(ad, sqrt(k.half_c + ad), k), s.v, k);
  s.x1 = s.x1 + vn;
  s.v = vn;
  return s.x1;
}

}  // namespace detail

// One fixed-period step; the coefficients can be shared between channels.
template <class R> constexpr R step(const Coeffs<R>& k, State<R>& s, R u) {
  return detail::step_with(s, u, static_cast<const detail::PeriodTerms<R>&>(k));
}

// x2 = v / T, the derivative in input units per second.
template <class R> constexpr R derivative(const Coeffs<R>& k, const State<R>& s) {
  return s.v * k.inv_T;
}

// A step over dt seconds (from timestamps). dt == T is step(k, s, u), bit for bit. A dt that
// check() would refuse as T (not finite and > 0, F dt^2 underflowing to 0, (alpha + 1) F dt^2
// beyond max/4, 1/dt not finite) refuses the sample (counted in rejected), as a NaN sample does.
// Otherwise the step runs with the period's own terms on v scaled to dt (x2 * dt) and back.
template <class R> constexpr R step(const Coeffs<R>& k, State<R>& s, R u, R dt) {
  if (dt == k.T) return step(k, s, u);
  if (!(k.F > R(0))) return s.x1;  // inert (F = 0, status.hpp): stays at 0, counts nothing
  if (!detail::period_in_range(k.F, k.alpha, dt) || !detail::within(u, max_sample<R>))
    return detail::refuse(s);
  const detail::PeriodTerms<R> p = detail::period_terms(k.F, k.alpha, dt);
  State<R> t{s.x1, derivative(k, s) * dt, s.rejected};
  detail::step_with(t, u, p);
  s.x1 = t.x1;
  s.v = t.v * p.inv_T * k.T;
  return s.x1;
}

namespace detail {

// Filter::reset(x1, x2), also used by each lane of a Bank.
template <class R> constexpr void reset_state(const PeriodTerms<R>& k, State<R>& s, R x1, R x2) {
  s.x1 = within(x1, max_sample<R>) ? x1 : R(0);
  const R lim = sqrt(k.c) * sqrt(max_sample<R>);
  s.v = !within(x2, float_limits<R>::max) ? R(0) : gsat(-lim, x2 * k.T, lim);
}

}  // namespace detail

template <class R> class Filter {
  static_assert(
      detail::is_floating<R>,
      "qsmf::Filter<R>: R must be float, double or a qsmf::Q<Int, Frac> fixed-point type");

 public:
  using params_type = Params<R>;

  // Starts at rest at zero (x1 = x2 = 0), as in the paper. Params that check() refuses give an
  // inert filter (status.hpp): it stays at 0 whatever it is fed.
  constexpr explicit Filter(const Params<R>& p) : k_(p) {}

  static constexpr Status check(const Params<R>& p) { return qsmf::check(p); }
  constexpr Status status() const { return k_.status(); }

  constexpr R step(R u) { return qsmf::step(k_, s_, u); }
  constexpr R step(R u, R dt) { return qsmf::step(k_, s_, u, dt); }

  constexpr R value() const { return s_.x1; }
  constexpr R derivative() const { return qsmf::derivative(k_, s_); }
  constexpr uint32_t rejected() const { return s_.rejected; }
  static constexpr uint32_t saturated() { return 0; }  // float state cannot saturate

  // Sets the state. A non-finite or out-of-range x1 (|x1| > max_sample) or a non-finite x2 is
  // replaced by 0. A finite x2 is limited to |x2 T| <= sqrt(c max_sample), the speed at which the
  // filter's own braking (at least c per sample^2) still stops within max_sample/2: a larger one
  // could carry x1 past the largest float before the step brakes it. Far beyond any real signal
  // (F = 200, T = 1 ms: |x2| <= 9e154 in double, 1e20 in float). The state keeps v = x2 T, so
  // derivative() returns x2 T / T, which can differ from x2 in the last bit.
  constexpr void reset(R x1, R x2) {
    if (k_.F > R(0)) detail::reset_state(k_, s_, x1, x2);  // inert: stays at 0
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

  constexpr const Coeffs<R>& coeffs() const { return k_; }
  constexpr const State<R>& state() const { return s_; }

 private:
  Coeffs<R> k_;
  State<R> s_{};
};

}  // namespace qsmf
