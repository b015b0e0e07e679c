#pragma once
// qsmf::VelocityStage<R>, R = float or double: qsmf's Filter followed by a constant-velocity
// Kalman filter (comparators/kalman_cv.hpp) on its output x1. value() is qsmf's x1, derivative()
// the Kalman filter's velocity. qsmf removes what is not a reading (impulses, dropouts: its
// acceleration bound cannot follow them), the Kalman filter smooths what is: its velocity is
// the minimum-variance estimate for the constant-velocity model, where qsmf's own x2 is a
// bang-bang state whose steps are the acceleration bound F T.
//
// One sample is checked once, against the Kalman filter's range (|u| <= max/2^32, NaN and +-Inf
// refused, counted, both states hold), which lies inside qsmf's (max/4), so qsmf's step runs
// without its own check (detail::step_with<R, false>, Filter's step without it). qsmf's x1 then
// stays within twice that range (it passes its input by at most its braking distance v^2/2c,
// and reset() limits the velocity so that this is at most half the range), inside what
// KalmanCV::update() takes, so the Kalman filter runs without a check either: the stage adds
// the Kalman filter's two multiplies, three adds and its state's loads and stores to qsmf's step
// (12 instructions on a Cortex-M4F, docs/velocity.md). Samples between max/2^32 and max/4,
// which Filter takes, the stage refuses.
// step(u, dt) steps both over dt (qsmf's step over dt, the Kalman filter's prediction over dt
// with the gains of that period); a dt either refuses (qsmf's rule, or outside T/2^16 .. 2^16 T)
// refuses the sample, counted.
#include <stdint.h>

#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class R> struct VelocityStageParams {
  Params<R> qsmf;  // F, alpha, T of the sliding mode filter
  R ratio;         // the Kalman filter's sigma_a / sigma_n in 1/s^2 (kalman_cv.hpp), period T
};

template <class R> class VelocityStage {
  static_assert(detail::is_floating<R>, "qsmf::VelocityStage<R>: R must be float or double");

 public:
  using params_type = VelocityStageParams<R>;
  static constexpr R max_sample = KalmanCV<R>::max_sample;

  // qsmf's parameters as Filter takes them (bad_F, bad_alpha, bad_T, bad_range), then the
  // Kalman filter's ratio with T (bad_param).
  static constexpr Status check(const params_type& p) {
    const Status s = qsmf::check(p.qsmf);
    if (s != Status::ok) return s;
    return KalmanCV<R>::check(KalmanCVParams<R>::from_ratio(p.ratio, p.qsmf.T));
  }

  // Starts at rest at zero. Params that fail check() give an inert stage (status.hpp): its
  // sample bound is -1, which every sample fails, so the output and the derivative stay 0; it
  // counts only the samples a working stage refuses too, and status() says why.
  constexpr explicit VelocityStage(const params_type& p)
      : status_(check(p)),
        c_(status_ == Status::ok ? p.qsmf : Params<R>{R(1), R(1), R(1)}),
        k_(KalmanCVParams<R>::from_ratio(status_ == Status::ok ? p.ratio : R(0), p.qsmf.T)),
        limit_(status_ == Status::ok ? max_sample : R(-1)) {}

  constexpr R step(R u) {
    if (!detail::within(u, limit_)) return refuse(u);
    // Filter's step without its check: |u| <= max/2^32 < max/4.
    const R y = detail::step_with<R, false>(s_, u, static_cast<const detail::PeriodTerms<R>&>(c_));
    k_.update(y);
    return y;
  }

  // A step over dt seconds; dt == T is step(u), bit for bit.
  constexpr R step(R u, R dt) {
    if (!detail::within(u, limit_)) return refuse(u);
    if (!k_.period_ok(dt)) return status_ == Status::ok ? refuse() : s_.x1;
    const uint32_t before = s_.rejected;
    const R y = qsmf::step(c_, s_, u, dt);
    if (s_.rejected != before) return y;  // qsmf refused the dt (counted there): both hold
    if (dt == c_.T)
      k_.update(y);
    else
      k_.update(y, dt);
    return y;
  }

  constexpr R value() const { return s_.x1; }
  constexpr R derivative() const { return k_.derivative(); }
  constexpr R qsmf_derivative() const { return qsmf::derivative(c_, s_); }  // qsmf's own x2
  constexpr uint32_t rejected() const { return detail::sat_add(rejected_, s_.rejected); }
  static constexpr uint32_t saturated() { return 0; }

  // Sets both filters' state: value() == x1, derivative() == x2 (the Kalman filter's; qsmf's x2
  // is the same, limited to |x2 T| <= sqrt(F T^2 max_sample), whose braking distance is half the
  // range). An out-of-range or non-finite x1 or x2 becomes 0 (kalman_cv.hpp). Not for an inert
  // stage, which stays at 0.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;
    k_.reset(x1, x2);
    const R lim = detail::sqrt(c_.c * max_sample) * c_.inv_T;
    const R v = k_.derivative();
    detail::reset_state(c_, s_, k_.value(), v > lim ? lim : (v < -lim ? -lim : v));
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

  constexpr Status status() const { return status_; }
  constexpr const Coeffs<R>& coeffs() const { return c_; }  // qsmf's
  constexpr const State<R>& state() const { return s_; }    // qsmf's
  constexpr const KalmanCV<R>& kalman() const { return k_; }

 private:
  // Holds both states; counts the sample unless it is one only an inert stage refuses.
  constexpr R refuse() { return refuse_sample(true); }
  constexpr R refuse(R u) { return refuse_sample(!detail::within(u, max_sample)); }
  constexpr R refuse_sample(bool counted) {
    if (counted) detail::sat_inc(rejected_);
    return s_.x1;
  }

  Status status_;
  Coeffs<R> c_;
  State<R> s_{};
  KalmanCV<R> k_;
  R limit_;
  uint32_t rejected_ = 0;
};

}  // namespace qsmf
