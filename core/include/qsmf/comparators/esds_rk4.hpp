#pragma once
// qsmf::EsdsRk4<R>, R = float or double: ESDS (1)-(2) integrated with the classical 4th-order
// Runge-Kutta method, as Emaru and Tsuchiya first implemented it (the paper, section 2.2). A
// higher order does not help here: the right-hand side -F sgn(sigma) is discontinuous on the
// sliding surface, so RK4 overshoots it and chatters like forward Euler (esds_euler.hpp), at
// four evaluations of sigma per sample.
//
// One step, the newest sample u = u(k) held over [t(k-1), t(k)], h = T:
//   f(x1, x2) = (x2, -F sgn(2F (x1 - u) + |x2| x2)),  sgn(0) = 0
//   k1 = f(x),  k2 = f(x + h/2 k1),  k3 = f(x + h/2 k2),  k4 = f(x + h k3)
//   x(k) = x(k-1) + h/6 (k1 + 2 k2 + 2 k3 + k4)
// Same Params<R> as Filter and EsdsEuler (alpha ignored, must still be valid).
#include "qsmf/comparators/detail/esds_state.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"

namespace qsmf {

template <class R> class EsdsRk4 : public detail::EsdsState<R, 8> {
  static_assert(detail::is_floating<R>, "qsmf::EsdsRk4<R>: R must be float or double");

 public:
  using params_type = Params<R>;

  // Starts at rest at zero (x1 = x2 = 0), as Filter does. Params that check() refuses give an
  // inert integrator (status.hpp): it keeps F = T = 0 and stays at 0.
  constexpr explicit EsdsRk4(const Params<R>& p)
      : EsdsRk4(detail::EsdsState<R, 8>::kept(p), check(p)) {}

  static constexpr Status check(const Params<R>& p) { return qsmf::check(p); }

  constexpr R step(R u) {
    if (this->refuse(u)) return x1_;  // NaN, +-Inf or beyond max/4: hold, count
    const R v1 = x2_;
    const R a1 = accel(x1_, v1, u);
    const R v2 = x2_ + half_T_ * a1;
    const R a2 = accel(x1_ + half_T_ * v1, v2, u);
    const R v3 = x2_ + half_T_ * a2;
    const R a3 = accel(x1_ + half_T_ * v2, v3, u);
    const R v4 = x2_ + T_ * a3;
    const R a4 = accel(x1_ + T_ * v3, v4, u);
    const R x1 = x1_ + sixth_T_ * (v1 + R(2) * v2 + R(2) * v3 + v4);
    const R x2 = x2_ + sixth_T_ * (a1 + R(2) * a2 + R(2) * a3 + a4);
    this->store(x1, x2);  // x1 at +-max/4, x2 at +-max/8: the sums of four slopes stay finite
    return x1_;
  }

  // value(), derivative(), rejected(), saturated(), reset(x1, x2), reset(u0): detail::EsdsState.

 private:
  using detail::EsdsState<R, 8>::x1_;
  using detail::EsdsState<R, 8>::x2_;

  // -F sgn(sigma); a NaN sigma (Inf - Inf with absurd states) gives 0.
  constexpr R accel(R x1, R x2, R u) const {
    const R sigma = two_F_ * (x1 - u) + detail::abs(x2) * x2;
    return sigma > R(0) ? -F_ : (sigma < R(0) ? F_ : R(0));
  }

  constexpr EsdsRk4(const Params<R>& p, Status s)
      : detail::EsdsState<R, 8>(s),
        F_(p.F),
        T_(p.T),
        half_T_(p.T / R(2)),
        sixth_T_(p.T / R(6)),
        two_F_(R(2) * p.F) {}

  R F_;
  R T_;
  R half_T_;
  R sixth_T_;
  R two_F_;
};

}  // namespace qsmf
