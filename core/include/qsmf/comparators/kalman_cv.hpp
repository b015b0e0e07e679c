#pragma once
// qsmf::KalmanCV<R>, R = float or double: the steady-state Kalman filter of the constant-velocity
// model, the alpha-beta tracker, the estimator an engineer reaches for when a velocity is wanted.
//
// Model (discrete white-noise acceleration, as in Bar-Shalom, Li and Kirubarajan, "Estimation
// with Applications to Tracking and Navigation"): position p and velocity p', a white
// acceleration of standard deviation sigma_a held over each period T, and measurements
// u = p + n with white n of standard deviation sigma_n. Its steady-state Kalman gain for the
// updated state is (alpha, beta / T), set by the tracking index (Kalata 1984)
//   Lambda = sigma_a T^2 / sigma_n = ratio * T^2,       ratio = sigma_a / sigma_n  [1/s^2],
// in closed form (Kalata's, rewritten without cancellation):
//   s = 2 Lambda / (sqrt(Lambda^2 + 8 Lambda) + Lambda),   alpha = s (2 - s),   beta = 2 s^2,
// so that beta^2 / (1 - alpha) = Lambda^2 (Kalata's relation). tests/core/comparators/
// make_golden.py checks these gains against scipy's solution of the discrete Riccati equation.
// The gains can also be given directly (any alpha-beta tracker, e.g. critically damped).
//
// One step, the state x1 (position) and v = T x2 (velocity in input units per sample):
//   p = x1 + v,  r = u - p,  x1 = p + alpha r,  v = v + beta r
// Two multiplies and three adds; derivative() = v / T.
// step(u, dt) predicts over dt instead (p = x1 + v dt/T) and, with a ratio, uses the gains of
// Lambda = ratio dt^2 (computed in the step: one square root and one division); with gains given
// directly they stay as given, beta then per dt.
//
// Range, why the step cannot overflow: the gains are limited to 0 < alpha <= 1 and
// 0 < beta <= min(4 (1 - sqrt(1 - alpha))^2, 2 - 2^-10): twice the damping of Kalata's pairs
// (beta = 2 (1 - sqrt(1 - alpha))^2; those of Lambda <= 1000 lie inside), which covers the
// critically damped and the Benedict-Bordner trackers, and keeps away from the oscillating
// corner near beta = 2. There the closed loop's impulse responses sum to at most 2.9 for x1 and
// 4094 for v (tests/core/comparators/make_golden.py, kalman_cv_bounds.txt, over a grid of the
// domain). Samples beyond max/2^32 are refused like NaN, so |x1| stays below max/2^30 and |v|
// below max/2^20 (below max/2^18 for update(), which takes |u| up to 4 max/2^32); step(u, dt)
// takes dt from T/2^16 to 2^16 T (others are refused as a bad dt), so v dt/T stays below max/4.
// Nothing in a step reaches Inf. (The sums are those of the fixed period; for a mix of periods
// the argument is not a proof: ExtremeSamplesKeepTheStateFinite tests it at the extremes.)
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

// Either ratio > 0 (then alpha = beta = 0) or the gains directly (ratio = 0): see the helpers.
template <class R> struct KalmanCVParams {
  static_assert(detail::is_floating<R>, "qsmf::KalmanCVParams<R>: R must be float or double");
  R ratio;  // sigma_a / sigma_n in 1/s^2: the acceleration noise per unit of measurement noise
  R alpha;  // position gain, 0 < alpha <= 1 (with ratio = 0)
  R beta;   // velocity gain (per sample), see the domain above (with ratio = 0)
  R T;      // sampling period in s

  static constexpr KalmanCVParams from_ratio(R ratio, R T) { return {ratio, R(0), R(0), T}; }
  static constexpr KalmanCVParams from_gains(R alpha, R beta, R T) {
    return {R(0), alpha, beta, T};
  }
};

template <class R> struct AlphaBeta {
  R alpha;
  R beta;  // per sample: the velocity gain is beta / T
};

namespace detail {

// The tracking index Lambda = ratio T^2 that check() takes. Above the largest the tracker is a
// pass-through with a two-point derivative (and beta nears the stability limit 2); below the
// smallest the gains of step(u, dt) down to dt = T/2^16 could underflow in float.
inline constexpr double kalman_max_index = 1000.0;  // step(u, dt) clamps Lambda to it
inline constexpr double kalman_min_index = 1e-20;

// Kalata's closed form (see the top of this file) for 0 < Lambda <= kalman_max_index.
template <class R> constexpr AlphaBeta<R> kalata_gains(R lambda) {
  const R s = R(2) * lambda / (sqrt(lambda * lambda + R(8) * lambda) + lambda);
  return AlphaBeta<R>{s * (R(2) - s), R(2) * s * s};
}

// The gain domain above, in double (NaN fails every comparison).
constexpr bool kalman_gains_ok(double alpha, double beta) {
  if (!(alpha > 0.0 && alpha <= 1.0 && beta > 0.0)) return false;
  const double w = 1.0 - sqrt(1.0 - alpha);
  const double damped = 4.0 * w * w;
  return beta <= (damped < 2.0 - 1.0 / 1024 ? damped : 2.0 - 1.0 / 1024);
}

}  // namespace detail

template <class R> class KalmanCV {
  static_assert(detail::is_floating<R>, "qsmf::KalmanCV<R>: R must be float or double");

 public:
  using params_type = KalmanCVParams<R>;

  // Samples beyond +-max/2^32 are refused like NaN (see the top of this file).
  static constexpr R max_sample = detail::float_limits<R>::max / R(4294967296.0);
  static constexpr R max_periods = R(65536);  // step(u, dt): dt from T/2^16 to 2^16 T

  // Domain: T finite and > 0 with 1/T finite (bad_T); a ratio > 0 with 1e-20 <= ratio T^2 <= 1000,
  // or the gains in the domain above (bad_param). NaN fails every comparison.
  static constexpr Status check(const params_type& p) {
    using detail::float_limits;
    if (!(p.T > R(0) && p.T <= float_limits<R>::max && R(1) / p.T <= float_limits<R>::max))
      return Status::bad_T;
    if (p.ratio != R(0) || p.alpha == R(0) || p.beta == R(0)) {
      if (!(p.ratio > R(0) && p.alpha == R(0) && p.beta == R(0))) return Status::bad_param;
      const double lambda = double(p.ratio) * double(p.T) * double(p.T);
      const bool in_range =
          lambda >= detail::kalman_min_index && lambda <= detail::kalman_max_index;
      return in_range ? Status::ok : Status::bad_param;
    }
    return detail::kalman_gains_ok(double(p.alpha), double(p.beta)) ? Status::ok
                                                                    : Status::bad_param;
  }

  // Starts at rest at zero. Params that fail check() give an inert filter (gains 0: the output
  // and the derivative stay 0, reset() keeps them there), and status() says why.
  constexpr explicit KalmanCV(const params_type& p) : status_(check(p)) {
    if (status_ != Status::ok) return;
    ratio_ = p.ratio;
    if (p.ratio > R(0)) {
      const AlphaBeta<double> g = detail::kalata_gains(double(p.ratio) * double(p.T) * double(p.T));
      g_ = AlphaBeta<R>{R(g.alpha), R(g.beta)};
    } else {
      g_ = AlphaBeta<R>{p.alpha, p.beta};
    }
    T_ = p.T;
    inv_T_ = R(1) / p.T;
  }

  constexpr R step(R u) {
    if (!detail::within(u, max_sample)) return refuse();  // NaN, +-Inf or out of range
    update(u);
    return x1_;
  }

  // A step over dt seconds. dt == T is step(u), bit for bit; a dt that is not finite or outside
  // [T/2^16, 2^16 T] refuses the sample (counted), as a NaN sample does.
  constexpr R step(R u, R dt) {
    if (dt == T_) return step(u);
    if (!period_ok(dt) || !detail::within(u, max_sample)) return refuse();
    update(u, dt);
    return x1_;
  }

  // Whether step(u, dt) takes this dt: T/2^16 <= dt <= 2^16 T (false for NaN).
  constexpr bool period_ok(R dt) const {
    const R q = dt * inv_T_;
    return q >= R(1) / max_periods && q <= max_periods;
  }

  // The steps without their checks, for a caller that has made them (|u| <= 4 max_sample,
  // period_ok(dt)): the velocity stage, which checks its sample once for qsmf and this filter.
  constexpr void update(R u) {
    const R p = x1_ + v_;
    const R r = u - p;
    x1_ = p + g_.alpha * r;
    v_ = v_ + g_.beta * r;
  }
  constexpr void update(R u, R dt) {
    const R q = dt * inv_T_;  // the step in periods
    AlphaBeta<R> g = g_;
    if (ratio_ > R(0)) {
      const R lambda = ratio_ * dt * dt;
      g = detail::kalata_gains(lambda < R(detail::kalman_max_index) ? lambda
                                                                    : R(detail::kalman_max_index));
    }
    const R p = x1_ + v_ * q;
    const R r = u - p;
    x1_ = p + g.alpha * r;
    v_ = v_ + g.beta * r / q;
  }

  constexpr R value() const { return x1_; }
  constexpr R derivative() const { return v_ * inv_T_; }  // x2 = v / T, input units per second
  constexpr uint32_t rejected() const { return rejected_; }
  static constexpr uint32_t saturated() { return 0; }  // the range above keeps the state finite

  // Sets the state: value() == x1, derivative() == x2 (to the last bit of x2 T / T). An x1 beyond
  // max_sample or a non-finite one becomes 0, an x2 with |x2 T| beyond 2^12 max_sample (the
  // largest v an accepted sample can cause) or non-finite becomes 0. A refused filter stays at 0.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;
    x1_ = detail::within(x1, max_sample) ? x1 : R(0);
    const R v = detail::within(x2, detail::float_limits<R>::max) ? x2 * T_ : R(0);
    v_ = detail::within(v, R(4096) * max_sample) ? v : R(0);
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

  constexpr Status status() const { return status_; }
  constexpr AlphaBeta<R> gains() const { return g_; }  // the gains step(u) uses
  constexpr R ratio() const { return ratio_; }         // 0 when the gains were given
  constexpr R period() const { return T_; }

 private:
  constexpr R refuse() {
    detail::sat_inc(rejected_);
    return x1_;
  }

  Status status_;
  AlphaBeta<R> g_{R(0), R(0)};
  R ratio_ = R(0);
  R T_ = R(1);
  R inv_T_ = R(1);
  R x1_ = R(0);
  R v_ = R(0);
  uint32_t rejected_ = 0;
};

}  // namespace qsmf
