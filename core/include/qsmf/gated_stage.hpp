#pragma once
// qsmf::GatedStage<R>, R = float or double: a constant-velocity Kalman filter (the alpha-beta
// tracker of comparators/kalman_cv.hpp) on the input, fed only the samples that lie within a
// gate of qsmf's output x1, coasting (x += v) through the others. value() is qsmf's x1,
// derivative() the Kalman filter's velocity.
//
// Why the input and not x1 (VelocityStage): qsmf's x1 follows a reading no faster than its
// acceleration bound, so a Kalman filter on x1 smooths qsmf's lag as well as the noise; here
// qsmf only says which samples are readings (an impulse, a false echo or a burst lies far from
// x1, which cannot jump to it), and the Kalman filter sees the readings themselves. The gate is
// qsmf's residual |u - x1| and not the Kalman filter's own innovation (a chi-square gate),
// because an innovation gate that refuses a real move keeps refusing it (the prediction runs
// away from the readings); qsmf's x1 reaches any reading in finite time, so the gate reopens.
// docs/tuning.md measures it against x2 and VelocityStage (issue 23's impulsive classes).
//
// One sample: qsmf's step (Filter's, without its check), then p = x + v; within the gate
// r = u - p, x = p + alpha r, v = v + beta r (KalmanCV::update, Kalata's gains of
// Lambda = ratio T^2); outside it x = p. The sample is checked once, against KalmanCV's range
// (|u| <= max/2^32, NaN and +-Inf refused, counted, every state holds), inside qsmf's (max/4).
// Range: alternating updates and coasts is a switched system whose products can grow (a coast
// is marginally stable, x += v with v fixed), so the Kalman filter's state is kept within
// |x|, |v| <= 2^16 max_sample (max/2^16), far beyond any value an accepted sample gives (KalmanCV:
// |v| <= 2^12 max_sample); a step that would leave it is clamped and counted (saturated()). From
// there p, r, x and v stay below max/2^13: no step can overflow. The Kalman filter is
// detail::GatedKalman, which the node's channel stage (hal/filter_stage.hpp) shares.
// step(u, dt) steps both over dt, as VelocityStage::step(u, dt) does: qsmf's step over dt, the
// Kalman filter's prediction over dt (p = x + v dt/T, also when it coasts) and, within the gate,
// the gains of Lambda = ratio dt^2 (KalmanCV::update(u, dt)); the gate stays |u - x1| <= gate. A
// dt either refuses (qsmf's rule, or outside T/2^16 .. 2^16 T) refuses the sample, counted,
// every state held; dt == T is step(u), bit for bit.
#include <stdint.h>

#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/detail/gated_kalman.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R> struct GatedStageParams {
  Params<R> qsmf;  // F, alpha, T of the sliding mode filter
  R ratio;         // the Kalman filter's sigma_a / sigma_n in 1/s^2 (kalman_cv.hpp), period T
  R gate;          // > 0, input units: the Kalman filter takes u where |u - x1| <= gate (+inf: all)
};

template <class R> class GatedStage {
  static_assert(detail::is_floating<R>, "qsmf::GatedStage<R>: R must be float or double");

 public:
  using params_type = GatedStageParams<R>;
  static constexpr R max_sample = KalmanCV<R>::max_sample;
  static constexpr R max_state = detail::GatedKalman<R>::max_state;

  // qsmf's parameters as Filter takes them (bad_F, bad_alpha, bad_T, bad_range), the Kalman
  // filter's ratio with T (bad_param), then the gate: bad_param unless > 0 (NaN fails).
  static constexpr Status check(const params_type& p) {
    const Status s = qsmf::check(p.qsmf);
    if (s != Status::ok) return s;
    const Status k = KalmanCV<R>::check(KalmanCVParams<R>::from_ratio(p.ratio, p.qsmf.T));
    if (k != Status::ok) return k;
    return p.gate > R(0) ? Status::ok : Status::bad_param;
  }

  // Starts at rest at zero. Params that fail check() give an inert stage (status.hpp): its
  // sample bound is -1, which every sample fails, so the output and the derivative stay 0; it
  // counts only the samples a working stage refuses too, and status() says why.
  constexpr explicit GatedStage(const params_type& p)
      : status_(check(p)),
        c_(status_ == Status::ok ? p.qsmf : Params<R>{R(1), R(1), R(1)}),
        k_(status_ == Status::ok ? detail::kalata_gains(p.ratio * p.qsmf.T * p.qsmf.T)
                                 : AlphaBeta<R>{R(0), R(0)},
           status_ == Status::ok ? p.ratio : R(0), c_.T),
        gate_(status_ == Status::ok ? p.gate : R(0)),
        limit_(status_ == Status::ok ? max_sample : R(-1)) {}

  constexpr R step(R u) {
    if (!detail::within(u, limit_)) return refuse(u);
    // Filter's step without its check: |u| <= max/2^32 < max/4.
    const R y = detail::step_with<R, false>(s_, u, static_cast<const detail::PeriodTerms<R>&>(c_));
    k_.step(u, detail::abs(u - y) <= gate_);
    return y;
  }

  // A step over dt seconds; dt == T is step(u), bit for bit.
  constexpr R step(R u, R dt) {
    if (!detail::within(u, limit_)) return refuse(u);
    if (!k_.period_ok(dt)) return status_ == Status::ok ? refuse() : s_.x1;
    if (dt == c_.T) return step(u);
    const uint32_t before = s_.rejected;
    const R y = qsmf::step(c_, s_, u, dt);
    if (s_.rejected != before) return y;  // qsmf refused the dt (counted there): both hold
    k_.step(u, detail::abs(u - y) <= gate_, dt);
    return y;
  }

  constexpr R value() const { return s_.x1; }
  constexpr R derivative() const { return k_.derivative(); }  // the Kalman filter's, units/s
  constexpr R kalman_value() const { return k_.value(); }
  constexpr R qsmf_derivative() const { return qsmf::derivative(c_, s_); }  // qsmf's own x2
  constexpr uint32_t rejected() const { return detail::sat_add(rejected_, s_.rejected); }
  constexpr uint32_t saturated() const { return k_.saturated(); }
  constexpr uint32_t coasted() const { return k_.coasted(); }  // samples outside the gate

  // Both filters at u0, at rest (qsmf-filter's start at its first accepted sample). A u0
  // outside the sample range is refused and counted, as step() refuses it. Not for an inert
  // stage, which stays at 0.
  constexpr void reset(R u0) {
    if (status_ != Status::ok) return;
    if (!detail::within(u0, max_sample)) {
      refuse(u0);
      return;
    }
    detail::reset_state(c_, s_, u0, R(0));
    k_.reset(u0, R(0));
  }
  // Both filters' state: value() == x1 (and the Kalman filter's position), derivative() == x2
  // (the Kalman filter's; qsmf's x2 is the same, limited as VelocityStage::reset limits it). An
  // x1 outside the sample range, an x2 T beyond max_state or a non-finite one becomes 0.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;
    const R x = detail::within(x1, max_sample) ? x1 : R(0);
    const R w = detail::within(x2, detail::float_limits<R>::max) ? x2 * c_.T : R(0);
    const R v = detail::within(w, max_state) ? w : R(0);
    k_.reset(x, v);
    const R lim = detail::sqrt(c_.c * max_sample);  // per sample, as VelocityStage's
    detail::reset_state(c_, s_, x, (v > lim ? lim : (v < -lim ? -lim : v)) * c_.inv_T);
  }

  constexpr Status status() const { return status_; }
  constexpr const Coeffs<R>& coeffs() const { return c_; }  // qsmf's
  constexpr const State<R>& state() const { return s_; }    // qsmf's
  constexpr AlphaBeta<R> gains() const { return k_.gains(); }
  constexpr R gate() const { return gate_; }

 private:
  // Holds every state; counts the sample unless it is one only an inert stage refuses.
  constexpr R refuse() {
    detail::sat_inc(rejected_);
    return s_.x1;
  }
  constexpr R refuse(R u) {
    if (!detail::within(u, max_sample)) detail::sat_inc(rejected_);
    return s_.x1;
  }

  Status status_;
  Coeffs<R> c_;
  State<R> s_{};
  detail::GatedKalman<R> k_;
  R gate_;
  R limit_;
  uint32_t rejected_ = 0;
};

}  // namespace qsmf
