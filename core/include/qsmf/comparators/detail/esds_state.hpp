#pragma once
// The state both explicit ESDS integrators (esds_euler.hpp, esds_rk4.hpp) keep, with the plumbing
// they share: refusing a bad sample (hold, count), clamping a new state (count), the accessors and
// reset(). Only the integration step differs between them, so only that lives in each class.
// X2Div sets the bound of x2: float max / X2Div (integer, as clang 14 has no float template
// arguments). Forward Euler adds one slope (X2Div = 1); RK4 sums four, so it keeps x2 within
// max/8 for those sums to stay finite.
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"  // qsmf::max_sample

namespace qsmf::detail {

template <class R, unsigned X2Div> class EsdsState {
 public:
  constexpr R value() const { return x1_; }
  constexpr R derivative() const { return x2_; }  // x2, the filter's own velocity state
  constexpr uint32_t rejected() const { return rejected_; }
  // Steps in which x1 (at +-max/4) or x2 (at +-max/X2Div) had to be clamped: only absurd inputs.
  constexpr uint32_t saturated() const { return saturated_; }

  constexpr Status status() const { return status_; }

  // Sets the state; a non-finite or out-of-range value is replaced by 0, as in Filter. An inert
  // integrator (status.hpp) stays at 0.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;
    x1_ = within(x1, qsmf::max_sample<R>) ? x1 : R(0);
    x2_ = within(x2, x2_max) ? x2 : R(0);
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

 protected:
  static constexpr R x2_max = float_limits<R>::max / R(X2Div);

  constexpr explicit EsdsState(Status s) : status_(s) {}
  // The params the integrator keeps: p itself, or all 0 when refused (F = T = 0 make every
  // slope and increment 0, so the state stays at 0: inert without a test per step).
  static constexpr Params<R> kept(const Params<R>& p) {
    return check(p) == Status::ok ? p : Params<R>{R(0), R(0), R(0)};
  }

  // True (and counted) for NaN, +-Inf or beyond max/4: the caller holds its output.
  constexpr bool refuse(R u) {
    if (within(u, qsmf::max_sample<R>)) return false;
    detail::sat_inc(rejected_);
    return true;
  }
  // Stores the new state, each component clamped to its bound (and counted if it had to be).
  constexpr void store(R x1, R x2) {
    x1_ = clamp(x1, qsmf::max_sample<R>);
    x2_ = clamp(x2, x2_max);
  }

  R x1_ = R(0);
  R x2_ = R(0);

 private:
  constexpr R clamp(R x, R lim) {
    if (within(x, lim)) return x;
    detail::sat_inc(saturated_);
    return x > R(0) ? lim : (x < R(0) ? -lim : R(0));  // NaN (not reachable) would become 0
  }

  uint32_t rejected_ = 0;
  uint32_t saturated_ = 0;
  Status status_;
};

}  // namespace qsmf::detail
