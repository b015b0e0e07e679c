#pragma once
// qsmf::AutoFilter<R, K>, R = float or double: a qsmf filter that chooses and re-chooses its own F
// while it runs, from its input alone (no truth, no recording, no heap).
//
// Beside the live Filter it steps K candidate filters on the same samples, at F values on a
// log-spaced ladder around the live F (F x ratio^(j - (K-1)/2), j = 0..K-1: with ratio 2 and
// K = 4, F/2.8, F/1.4, 1.4 F, 2.8 F). Each filter, the live one too, is scored by the offline
// tuner's estimate of its mean square error (docs/tuning.md, "Method") made recursive:
//
//   S <- S + g ((x1(k) - u(k))^2 + 2 s2 dx1(k)/du(k) - S),   g = 1 / (memory_s / T)
//
// an exponentially forgetting mean of Stein's unbiased risk estimate (the constant -s2 of every
// term is left out: it is the same for every filter). dx1/du comes from the step itself
// (detail/step_sensitivity.hpp). s2, the noise variance, is a forgetting mean too: of the second
// difference of the input, e = u(k) - 2u(k-1) + u(k-2), whose variance is 6 s2 for white noise on
// a signal that is smooth at the sampling rate; |e| is clipped at 3 times its running mean first,
// so that an impulse moves it by little. A sample is masked (scored by no filter, stepped by all)
// when it lies more than 5 running mean absolute deviations from the live filter's one-step
// prediction x1 + T x2, for at most 8 samples in a row (a longer run is a real change of level).
//
// Every epoch (a quarter of the memory) the best candidate is compared with the live filter: if
// its estimated error (S - s2) is below (1 - margin) times the live one's in two epochs in a row,
// the live filter takes the candidate's F (a switch) and the ladder is re-centred on it. A switch
// is bumpless: the new live filter starts from the old one's state (x1, x2), so the output does
// not jump (its next step moves by at most |T x2| + alpha c, as any step of (21) does); the
// candidates restart from the same state, with the live score, so that they must win again.
//
// Assumptions and limits: the noise is white (the offline tuner's lag-1 correction for correlated
// noise is not made here), alpha stays as given, the ladder cannot leave [F_min, F_max], and the
// first epoch decides nothing (the noise estimate settles). Cost: K + 1 filter steps per sample
// plus K + 1 score updates; state (K + 1) x (Filter + score). step(u, dt) with dt != T steps every
// filter over dt and scores nothing.
#include <stddef.h>
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/detail/step_sensitivity.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

// What the scores estimate: the error of the value x1, or of the derivative x2.
enum class AutoObjective : uint8_t { value, derivative };

template <class R> struct AutoParams {
  static_assert(detail::is_floating<R>, "qsmf::AutoParams<R>: R must be float or double");
  Params<R> start;  // the first live tuning (F, alpha, T); alpha and T stay
  R F_min;          // the range the live F may take, 0 < F_min <= start.F <= F_max
  R F_max;
  R ratio = R(4);      // the ladder's step in F, > 1
  R memory_s = R(10);  // the scores' time constant in s, at least 8 T
  R margin = R(0.05);  // a candidate must be this much better (0 <= margin < 1)
  AutoObjective objective = AutoObjective::value;
  bool adapt_alpha = false;  // also choose alpha (else it stays as start.alpha)
};

template <class R> constexpr Status check(const AutoParams<R>& p) {
  const Status s = check(p.start);
  if (s != Status::ok) return s;
  using detail::float_limits;
  if (!(p.F_min > R(0) && p.F_min <= p.start.F && p.start.F <= p.F_max &&
        p.F_max <= float_limits<R>::max))
    return Status::bad_F;
  if (check(Params<R>{p.F_min, p.start.alpha, p.start.T}) != Status::ok ||
      check(Params<R>{p.F_max, p.start.alpha, p.start.T}) != Status::ok)
    return Status::bad_range;
  if (!(p.ratio > R(1) && p.ratio <= R(1e6))) return Status::bad_param;
  if (!(p.memory_s >= R(8) * p.start.T && p.memory_s / p.start.T <= R(1e9)))
    return Status::bad_param;
  if (!(p.margin >= R(0) && p.margin < R(1))) return Status::bad_param;
  // Not built yet: refused rather than silently scored for the value.
  if (p.objective != AutoObjective::value || p.adapt_alpha) return Status::bad_param;
  return Status::ok;
}

template <class R, size_t K> class AutoFilter {
  static_assert(detail::is_floating<R>, "qsmf::AutoFilter<R, K>: R must be float or double");
  static_assert(K >= 2 && K <= 32, "qsmf::AutoFilter<R, K>: K candidates, 2 to 32");

 public:
  using params_type = AutoParams<R>;

  // Starts at rest at zero with F = p.start.F, as Filter does. Params that check() refuses give
  // an inert filter (status.hpp): it stays at 0 and never switches.
  constexpr explicit AutoFilter(const AutoParams<R>& p) : p_(p), status_(check(p)) {
    if (status_ != Status::ok) return;
    F_ = p.start.F;
    live_.f = Filter<R>{p.start};
    gain_ = p.start.T / p.memory_s;
    epoch_ = uint32_t(p.memory_s / p.start.T / R(4));
    half_step_ = detail::sqrt(p.ratio);
    recentre();
  }

  static constexpr Status check(const AutoParams<R>& p) { return qsmf::check(p); }
  constexpr Status status() const { return status_; }

  constexpr R step(R u) {
    if (!detail::within(u, max_sample<R>) || status_ != Status::ok) {
      if (!detail::within(u, max_sample<R>)) detail::sat_inc(rejected_);
      return live_.f.value();
    }
    const bool scored = observe(u);
    if (scored) weight_ += gain_ * (R(1) - weight_);
    step_scored(live_, u, scored);
    for (size_t j = 0; j < K; ++j) step_scored(cand_[j], u, scored);
    if (++in_epoch_ >= epoch_) decide();
    return live_.f.value();
  }

  // A step over dt seconds (timestamps): every filter steps over dt; dt == T is step(u).
  constexpr R step(R u, R dt) {
    if (dt == p_.start.T) return step(u);
    if (status_ != Status::ok) return live_.f.value();
    const uint32_t before = live_.f.rejected();
    live_.f.step(u, dt);
    if (live_.f.rejected() != before) detail::sat_inc(rejected_);
    for (size_t j = 0; j < K; ++j) cand_[j].f.step(u, dt);
    have_ = 0;  // the second difference needs equal periods: start it again
    return live_.f.value();
  }

  constexpr R value() const { return live_.f.value(); }
  constexpr R derivative() const { return live_.f.derivative(); }
  constexpr uint32_t rejected() const { return rejected_; }
  static constexpr uint32_t saturated() { return 0; }
  constexpr uint32_t switches() const { return switches_; }
  // The live tuning: F as chosen now, alpha and T as given.
  constexpr Params<R> params() const { return Params<R>{F_, p_.start.alpha, p_.start.T}; }
  // Candidate j's F now (j < K), for reports.
  constexpr R candidate_F(size_t j) const { return j < K ? cand_[j].f.coeffs().F : R(0); }
  // The running estimates, for reports: the noise variance s2 and the live filter's error.
  constexpr R noise_variance() const { return s2_; }
  constexpr R live_error() const { return error(live_); }

  // As Filter::reset: every filter takes (x1, x2); the tuning and the scores stay.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;
    live_.f.reset(x1, x2);
    for (size_t j = 0; j < K; ++j) cand_[j].f.reset(live_.f.value(), live_.f.derivative());
    have_ = 0;
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

 private:
  struct Lane {
    Filter<R> f{Params<R>{}};  // inert until set
    R score = R(0);            // the forgetting sum of SURE terms (without -s2)
  };

  // The lane's estimated mean square error: its score as a mean (the forgetting sum started at 0,
  // so divided by the weight it has gathered) less the noise variance.
  constexpr R error(const Lane& l) const { return weight_ > R(0) ? l.score / weight_ - s2_ : R(0); }

  // The noise estimate and the mask, from the sample and the live filter's prediction; true when
  // the sample is scored.
  constexpr bool observe(R u) {
    const R pred = live_.f.value() + live_.f.state().v;
    const R r = detail::abs(u - pred);
    bool masked = false;
    if (have_ >= 2) {
      // Forgetting means of |e| and |r|, each clipped at 3 times its mean so far so that an
      // impulse moves it little; the sums start at 0, so each mean is its sum over the weight
      // gathered (w -> 1), which keeps the first seconds unbiased (a clip against a mean still
      // rising from 0 would hold it near 0 for tens of seconds).
      w_obs_ += gain_ * (R(1) - w_obs_);
      const R mean_e = acc_e_ / w_obs_, mean_r = acc_r_ / w_obs_;  // of the samples before
      const R e = detail::abs(u - R(2) * u1_ + u2_);
      acc_e_ += gain_ * ((e < R(3) * mean_e || have_ < 3 ? e : R(3) * mean_e) - acc_e_);
      // E|e| = sqrt(2/pi) sd(e) for Gaussian e, and Var(e) = 6 s2.
      const R sd_e = acc_e_ / w_obs_ * R(1.2533141373155003);
      s2_ = sd_e * sd_e / R(6);
      masked = have_ >= 3 && r > R(5) * mean_r && masked_run_ < 8u;
      // Updated on masked samples too (clipped), so that it follows noise that grows: it would
      // otherwise mask the new noise for good.
      acc_r_ += gain_ * ((r < R(3) * mean_r || have_ < 3 ? r : R(3) * mean_r) - acc_r_);
      have_ = 3;
    } else {
      ++have_;
    }
    masked_run_ = masked ? masked_run_ + 1u : 0u;
    u2_ = u1_;
    u1_ = u;
    return !masked && seen_ >= epoch_;
  }

  constexpr void step_scored(Lane& l, R u, bool scored) {
    const R v = l.f.state().v;
    l.f.step(u);
    if (!scored) return;
    const R d = l.f.value() - u;
    const R D = detail::step_sensitivity(l.f.coeffs(), v, l.f.state().v).D;
    l.score += gain_ * (d * d + R(2) * s2_ * D - l.score);
  }

  constexpr void decide() {
    in_epoch_ = 0;
    if (seen_ < epoch_) {  // the first epoch: the noise estimate settles, nothing is judged
      seen_ = epoch_;
      return;
    }
    size_t best = 0;
    for (size_t j = 1; j < K; ++j)
      if (cand_[j].score < cand_[best].score) best = j;
    const R live_mse = error(live_);
    const bool wins = cand_[best].f.status() == Status::ok && live_mse > R(0) &&
                      error(cand_[best]) < (R(1) - p_.margin) * live_mse;
    if (!wins) {
      streak_ = 0;
      return;
    }
    if (streak_ == 0 || best != streak_index_) {
      streak_ = 1;
      streak_index_ = best;
      return;
    }
    // Two epochs in a row: switch, bumplessly.
    const R x1 = live_.f.value(), x2 = live_.f.derivative();
    F_ = ladder_F(best);
    live_.f = Filter<R>{Params<R>{F_, p_.start.alpha, p_.start.T}};
    live_.f.reset(x1, x2);
    live_.score = cand_[best].score;
    detail::sat_inc(switches_);
    streak_ = 0;
    recentre();
  }

  // Candidate j's F: F x ratio^(j - (K-1)/2), within [F_min, F_max].
  constexpr R ladder_F(size_t j) const {
    R f = F_;
    for (size_t i = 0; i < K - 1; ++i) f = f / half_step_;  // F ratio^(-(K-1)/2)
    for (size_t i = 0; i < 2 * j; ++i) f = f * half_step_;
    return f < p_.F_min ? p_.F_min : (f > p_.F_max ? p_.F_max : f);
  }

  // The candidates on the ladder around the live F, from the live state and with its score.
  constexpr void recentre() {
    for (size_t j = 0; j < K; ++j) {
      cand_[j].f = Filter<R>{Params<R>{ladder_F(j), p_.start.alpha, p_.start.T}};
      cand_[j].f.reset(live_.f.value(), live_.f.derivative());
      cand_[j].score = live_.score;
    }
  }

  AutoParams<R> p_;
  Status status_;
  Lane live_{};
  Lane cand_[K] = {};
  R weight_ = R(0);  // the weight every score has gathered: 1 - (1 - g)^(scored samples)
  R F_ = R(0);
  R gain_ = R(0);
  R half_step_ = R(1);
  R s2_ = R(0);
  R acc_e_ = R(0);  // forgetting sums of the clipped |e| and |r|; their means are acc / w_obs_
  R acc_r_ = R(0);
  R w_obs_ = R(0);
  R u1_ = R(0);
  R u2_ = R(0);
  uint32_t epoch_ = 1;
  uint32_t in_epoch_ = 0;
  uint32_t seen_ = 0;
  uint32_t have_ = 0;
  uint32_t masked_run_ = 0;
  uint32_t streak_ = 0;
  size_t streak_index_ = 0;
  uint32_t switches_ = 0;
  uint32_t rejected_ = 0;
};

}  // namespace qsmf
