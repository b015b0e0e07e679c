#pragma once
// qsmf::OneEuro<R>, R = float or double: the 1-euro filter of Casiez, Roussel and Vogel ("1 EUR
// Filter: A Simple Speed-based Low-pass Filter for Noisy Input in Interactive Systems", CHI 2012),
// an exponential smoother whose cutoff rises with the estimated speed: little lag when the
// signal moves, strong smoothing when it rests. Widely used for noisy realtime input.
//
// With a fixed period T, per step (the paper's algorithm, in this order):
//   dx   = (u - x(k-1)) / T                          raw derivative from the previous output
//   dx^  = dx^(k-1) + alpha(d_cutoff) (dx - dx^(k-1))     its low-pass: the derivative estimate
//   fc   = min_cutoff + beta |dx^|
//   x(k) = x(k-1) + alpha(fc) (u - x(k-1))           the output
// with alpha(f) = 1 / (1 + tau / T), tau = 1 / (2 pi f), computed as r / (1 + r), r = 2 pi T f:
// one division per step and no libm (an infinite fc gives alpha = 1, never NaN).
// The paper's first sample (x = u, dx = 0) is reset(u0); a constructed filter starts at rest at 0.
//
// dx is taken against the previous OUTPUT, as the paper's pseudocode has it (x - hatxprev) and
// as the authors' own C++ does since 2023 (some older ports use the previous raw sample). So dx^,
// speed() here, is the speed signal that steers the cutoff, not a velocity: while the output lags
// a ramp of slope v it settles near v / alpha, not v. derivative() is therefore, as for the other
// smoothers, the backward difference of the output, (x(k) - x(k-1)) / T, which settles at v.
#include "qsmf/comparators/detail/setup_math.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R> struct OneEuroParams {
  static_assert(detail::is_floating<R>, "qsmf::OneEuroParams<R>: R must be float or double");
  R min_cutoff;  // Hz, the cutoff at rest, 0 < min_cutoff < 1/(2T)
  R beta;        // s (cutoff Hz per unit/s of speed), >= 0; 0 makes it a plain exponential smoother
  R d_cutoff;    // Hz, the cutoff of the derivative's smoother, 0 < d_cutoff < 1/(2T)
  R T;           // sampling period in s
};

template <class R> constexpr Status check(const OneEuroParams<R>& p) {
  using detail::float_limits;
  if (!(p.T > R(0) && p.T <= float_limits<R>::max)) return Status::bad_T;
  const R nyquist = R(0.5) / p.T;
  if (!(p.min_cutoff > R(0) && p.min_cutoff < nyquist)) return Status::bad_cutoff;
  if (!(p.d_cutoff > R(0) && p.d_cutoff < nyquist)) return Status::bad_cutoff;
  if (!(p.beta >= R(0) && p.beta <= float_limits<R>::max)) return Status::bad_param;
  if (!(R(1) / p.T <= float_limits<R>::max)) return Status::bad_T;
  return Status::ok;
}

template <class R> class OneEuro {
  static_assert(detail::is_floating<R>, "qsmf::OneEuro<R>: R must be float or double");

 public:
  using params_type = OneEuroParams<R>;

  // Starts at rest at zero. Params that check() refuses give an inert filter (status.hpp): every
  // coefficient 0, so both smoothers' gains alpha_of(0) are 0 and the state stays at 0.
  constexpr explicit OneEuro(const OneEuroParams<R>& p)
      : OneEuro(check(p) == Status::ok ? p : OneEuroParams<R>{}, check(p)) {}

  static constexpr Status check(const OneEuroParams<R>& p) { return qsmf::check(p); }
  constexpr Status status() const { return status_; }

  constexpr R step(R u) {
    if (!detail::within(u, max_sample<R>)) {  // NaN, +-Inf or beyond max/4: hold, count
      detail::sat_inc(rejected_);
      return x_;
    }
    const R diff = u - x_;  // |diff| <= max/2: finite
    R dx = diff * inv_T_;
    // A huge sample with a small T can overflow dx; clamp it so that dx^ stays finite (a convex
    // combination of finite values) and the next difference cannot become Inf - Inf.
    if (!detail::within(dx, max_sample<R>)) {
      dx = dx > R(0) ? max_sample<R> : -max_sample<R>;
      detail::sat_inc(saturated_);
    }
    dx_ = dx_ + alpha_d_ * (dx - dx_);
    const R fc = min_cutoff_ + beta_ * detail::abs(dx_);
    x_prev_ = x_;
    x_ = x_ + alpha_of(two_pi_T_ * fc) * diff;
    return x_;
  }

  constexpr R value() const { return x_; }
  // Backward difference of the output, (x(k) - x(k-1)) / T: the velocity in units/s.
  constexpr R derivative() const { return (x_ - x_prev_) * inv_T_; }
  // dx^: the paper's smoothed speed signal, (u - x(k-1))/T low-passed at d_cutoff (see above).
  constexpr R speed() const { return dx_; }
  constexpr uint32_t rejected() const { return rejected_; }
  constexpr uint32_t saturated() const { return saturated_; }  // steps in which dx was clamped

  // Sets the output to x1 and the velocity to x2: derivative() == x2 (the previous output is
  // taken as x1 - x2 T) and the speed signal dx^ = x2. Invalid values become 0. reset(u0) is the
  // paper's first sample (x = u0, dx^ = 0).
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;  // inert
    x_ = detail::within(x1, max_sample<R>) ? x1 : R(0);
    dx_ = detail::within(x2, max_sample<R>) ? x2 : R(0);
    const R prev = x_ - dx_ * T_;
    x_prev_ = detail::within(prev, max_sample<R>) ? prev : x_;
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

 private:
  // alpha = 1 / (1 + tau/T) with tau = 1/(2 pi f) is r / (1 + r), r = 2 pi T f (exact to
  // rounding for small r, where 1 - 1/(1 + r) would cancel); a huge r (fc near Inf) gives 1
  // instead of Inf/Inf.
  static constexpr R alpha_of(R r) { return r < R(1e30) ? r / (R(1) + r) : R(1); }

  // p is all 0 when refused: then inv_T is 0 too, not 1/0.
  constexpr OneEuro(const OneEuroParams<R>& p, Status s)
      : min_cutoff_(p.min_cutoff),
        beta_(p.beta),
        T_(p.T),
        inv_T_(s == Status::ok ? R(1) / p.T : R(0)),
        two_pi_T_(R(2.0 * detail::pi) * p.T),
        alpha_d_(alpha_of(two_pi_T_ * p.d_cutoff)),
        status_(s) {}

  R min_cutoff_;
  R beta_;
  R T_;
  R inv_T_;
  R two_pi_T_;
  R alpha_d_;
  R x_ = R(0);
  R x_prev_ = R(0);
  R dx_ = R(0);
  uint32_t rejected_ = 0;
  uint32_t saturated_ = 0;
  Status status_;
};

}  // namespace qsmf
