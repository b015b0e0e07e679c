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
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"

namespace qsmf {

template <class R> class EsdsRk4 {
  static_assert(detail::is_floating<R>, "qsmf::EsdsRk4<R>: R must be float or double");

 public:
  // Starts at rest at zero (x1 = x2 = 0), as Filter does. Params must pass validate().
  constexpr explicit EsdsRk4(const Params<R>& p)
      : F_(p.F), T_(p.T), half_T_(p.T / R(2)), sixth_T_(p.T / R(6)), two_F_(R(2) * p.F) {}

  constexpr R step(R u) {
    if (!detail::within(u, max_sample<R>)) {  // NaN, +-Inf or beyond max/4: hold, count
      if (rejected_ != 0xFFFFFFFFu) ++rejected_;
      return x1_;
    }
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
    x1_ = clamp(x1, max_sample<R>);
    x2_ = clamp(x2, detail::float_limits<R>::max / R(8));  // the sums of four slopes stay finite
    return x1_;
  }

  constexpr R value() const { return x1_; }
  constexpr R derivative() const { return x2_; }  // x2, the filter's own velocity state
  constexpr uint32_t rejected() const { return rejected_; }
  // Steps in which x1 (at +-max/4) or x2 (at +-max/8) had to be clamped: only absurd inputs.
  constexpr uint32_t saturated() const { return saturated_; }

  // Sets the state; a non-finite or out-of-range value is replaced by 0, as in Filter.
  constexpr void reset(R x1, R x2) {
    x1_ = detail::within(x1, max_sample<R>) ? x1 : R(0);
    x2_ = detail::within(x2, detail::float_limits<R>::max / R(8)) ? x2 : R(0);
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

 private:
  // -F sgn(sigma); a NaN sigma (Inf - Inf with absurd states) gives 0.
  constexpr R accel(R x1, R x2, R u) const {
    const R sigma = two_F_ * (x1 - u) + detail::abs(x2) * x2;
    return sigma > R(0) ? -F_ : (sigma < R(0) ? F_ : R(0));
  }
  constexpr R clamp(R x, R lim) {
    if (detail::within(x, lim)) return x;
    if (saturated_ != 0xFFFFFFFFu) ++saturated_;
    return x > R(0) ? lim : (x < R(0) ? -lim : R(0));
  }

  R F_;
  R T_;
  R half_T_;
  R sixth_T_;
  R two_F_;
  R x1_ = R(0);
  R x2_ = R(0);
  uint32_t rejected_ = 0;
  uint32_t saturated_ = 0;
};

}  // namespace qsmf
