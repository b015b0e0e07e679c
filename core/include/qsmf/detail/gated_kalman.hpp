#pragma once
// detail::GatedKalman<R>: the gated stage's Kalman filter (qsmf/gated_stage.hpp) without qsmf:
// the alpha-beta tracker of comparators/kalman_cv.hpp, told per step whether to take its input
// or to coast (x += v), with the gated stage's range guard. One class for GatedStage and for the
// node's channel stage (hal/filter_stage.hpp), so that the two step the same bits.
//
// Range: alternating updates and coasts can grow (a coast is marginally stable), so the state is
// kept within |x|, |v| <= max_state = 2^16 max_sample, clamped and counted (saturated()). The
// caller takes an input only within max_sample (gated_stage.hpp's argument then bounds every
// intermediate below max/2^13 at the period T). Over dt, the prediction x + v dt/T can reach
// max + max/2^16 (v at max_state, dt = 2^16 T), which may round to Inf: it is clamped first, and
// from there r, x and beta r / (dt/T) (beta / (dt/T) <= 1000, kalata_gains of ratio dt^2 clamped
// to 1000) stay finite.
#include <stdint.h>

#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"

namespace qsmf::detail {

template <class R> class GatedKalman {
 public:
  static constexpr R max_sample = KalmanCV<R>::max_sample;
  static constexpr R max_state = max_sample * R(65536);

  // g: the gains at T; ratio: KalmanCV's sigma_a / sigma_n, for the gains of another dt.
  constexpr GatedKalman(AlphaBeta<R> g, R ratio, R T) : g_(g), ratio_(ratio), inv_T_(R(1) / T) {}

  // One period T: p = x + v, then with take r = z - p, x = p + alpha r, v = v + beta r
  // (KalmanCV::update, bit for bit), without it x = p (counted as coasted).
  constexpr void step(R z, bool take) {
    const R p = x_ + v_;
    if (take) {
      const R r = z - p;
      x_ = p + g_.alpha * r;
      v_ = v_ + g_.beta * r;
    } else {
      x_ = p;
      sat_inc(coasted_);
    }
    guard(false);
  }

  // Over dt (period_ok(dt)): KalmanCV::update(z, dt)'s prediction and gains, bit for bit.
  constexpr void step(R z, bool take, R dt) {
    const R q = dt * inv_T_;
    R p = x_ + v_ * q;
    const bool over = !within(p, max_state);
    if (over) p = clamp(p);
    if (take) {
      const R lambda = ratio_ * dt * dt;
      const AlphaBeta<R> g =
          kalata_gains(lambda < R(kalman_max_index) ? lambda : R(kalman_max_index));
      const R r = z - p;
      x_ = p + g.alpha * r;
      v_ = v_ + g.beta * r / q;
    } else {
      x_ = p;
      sat_inc(coasted_);
    }
    guard(over);
  }

  // As KalmanCV::period_ok: T/2^16 <= dt <= 2^16 T (false for NaN).
  constexpr bool period_ok(R dt) const {
    const R q = dt * inv_T_;
    return q >= R(1) / KalmanCV<R>::max_periods && q <= KalmanCV<R>::max_periods;
  }

  // x and v (per sample) as given: the caller keeps them within max_state.
  constexpr void reset(R x, R v) {
    x_ = x;
    v_ = v;
  }

  constexpr R value() const { return x_; }
  constexpr R per_sample() const { return v_; }
  constexpr R derivative() const { return v_ * inv_T_; }
  constexpr AlphaBeta<R> gains() const { return g_; }
  constexpr uint32_t coasted() const { return coasted_; }
  constexpr uint32_t saturated() const { return saturated_; }

 private:
  static constexpr R clamp(R z) {
    return z > max_state ? max_state : (z < -max_state ? -max_state : z);
  }
  constexpr void guard(bool over) {
    if (over || !within(x_, max_state) || !within(v_, max_state)) {
      x_ = clamp(x_);
      v_ = clamp(v_);
      sat_inc(saturated_);
    }
  }

  AlphaBeta<R> g_;
  R ratio_;
  R inv_T_;
  R x_ = R(0), v_ = R(0);  // v per sample
  uint32_t coasted_ = 0, saturated_ = 0;
};

}  // namespace qsmf::detail
