#pragma once
// qsmf::EsdsEuler<R>, R = float or double: ESDS, the quadratic sliding mode filter (1)-(2) of the
// paper (Emaru and Tsuchiya), integrated with the explicit forward-Euler method. It is the
// baseline the paper's backward-Euler algorithm (21) improves on: with a discontinuous sgn() an
// explicit step cannot land on the sliding surface, so the state overshoots it and chatters
// around x1 = u forever (x2 changes sign every few samples), with an amplitude of about F*T^2.
// The paper's own explicit method (FCM) is not published in detail; forward Euler stands in.
//
// One step, in exactly this order (every right-hand side uses the state before the step, i.e.
// the derivatives are evaluated at (x1(k-1), x2(k-1)) with the newest sample u(k) held):
//   sigma = 2F (x1(k-1) - u(k)) + |x2(k-1)| x2(k-1)                                     (2)
//   x1(k) = x1(k-1) + T x2(k-1)                                                        (1a)
//   x2(k) = x2(k-1) - T F sgn(sigma),   sgn(0) = 0                                     (1b)
// so the output x1(k) reacts to u(k) one sample later, as forward Euler does.
//
// ESDS with backward Euler (22) ("ESDS-BE") needs no class of its own: it is qsmf::Filter with
// alpha = 1, see esds_be_params() below.
#include "qsmf/comparators/detail/esds_state.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"

namespace qsmf {

// Params for ESDS-BE, algorithm (22): qsmf::Filter<R> f{qsmf::esds_be_params(200.0, 0.001)};
template <class R> constexpr Params<R> esds_be_params(R F, R T) { return Params<R>{F, R(1), T}; }

// EsdsEuler takes the same Params<R> as Filter and is checked by the same check(); alpha is
// ignored (system (1) has no alpha) but must still be valid (>= 1), so one Params value can
// configure every sliding mode filter.
template <class R> class EsdsEuler : public detail::EsdsState<R, 1> {
  static_assert(detail::is_floating<R>, "qsmf::EsdsEuler<R>: R must be float or double");

 public:
  using params_type = Params<R>;

  // Starts at rest at zero (x1 = x2 = 0), as Filter does. Params that check() refuses give an
  // inert integrator (status.hpp): it keeps F = T = 0 and stays at 0.
  constexpr explicit EsdsEuler(const Params<R>& p)
      : EsdsEuler(detail::EsdsState<R, 1>::kept(p), check(p)) {}

  static constexpr Status check(const Params<R>& p) { return qsmf::check(p); }

  constexpr R step(R u) {
    if (this->refuse(u)) return x1_;  // NaN, +-Inf or beyond max/4: hold, count
    // sigma can be +-Inf for huge states, or NaN (Inf - Inf); NaN then gives sgn = 0, and the
    // clamps below keep the state finite in every case.
    const R sigma = two_F_ * (x1_ - u) + detail::abs(x2_) * x2_;
    const R s = sigma > R(0) ? R(1) : (sigma < R(0) ? R(-1) : R(0));
    const R x1 = x1_ + T_ * x2_;
    const R x2 = x2_ - TF_ * s;
    this->store(x1, x2);  // x1 clamped at +-max/4, x2 at +-max (counted in saturated())
    return x1_;
  }

  // value(), derivative(), rejected(), saturated(), reset(x1, x2), reset(u0): detail::EsdsState.

  constexpr R F() const { return F_; }
  constexpr R T() const { return T_; }

 private:
  using detail::EsdsState<R, 1>::x1_;
  using detail::EsdsState<R, 1>::x2_;

  constexpr EsdsEuler(const Params<R>& p, Status s)
      : detail::EsdsState<R, 1>(s), F_(p.F), T_(p.T), two_F_(R(2) * p.F), TF_(p.T * p.F) {}

  R F_;
  R T_;
  R two_F_;  // 2F
  R TF_;     // T*F: the change of x2 per step
};

}  // namespace qsmf
