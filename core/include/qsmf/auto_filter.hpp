#pragma once
// qsmf::AutoFilter<R, K>, R = float or double: a qsmf filter that chooses and re-chooses its own F
// while it runs, from its input alone (no truth, no recording, no heap).
//
// Candidates: K values of F on a log-spaced ladder around the live F (F x ratio^(j - (K-1)/2),
// j = 0..K-1: with ratio 4 and K = 4, F/8, F/2, 2F, 8F). Score: the offline tuner's estimate of
// the mean square error (docs/tuning.md, "Method"), Stein's unbiased risk estimate per sample,
//
//   t(k) = (x1(k) - u(k))^2 + 2 s2 dx1(k)/du(k)     (its constant -s2 left out)
//
// with dx1/du from the step itself (detail/step_sensitivity.hpp). The live filter's t is a
// forgetting mean over memory_s (live_error()). s2, the noise variance, is a forgetting mean too:
// of the second difference of the input, e = u(k) - 2u(k-1) + u(k-2), whose variance is 6 s2 for
// white noise on a signal that is smooth at the sampling rate; |e| is clipped at 3 times its
// running mean first, so that an impulse moves it by little. A sample is masked (scored by no
// filter, stepped by all) when it lies more than 5 running mean absolute deviations from the live
// filter's one-step prediction x1 + T x2, for at most 8 samples in a row (a longer run is a real
// change of level).
//
// Evaluation windows, so that the cost per sample does not grow with K (a Cortex-M4F runs K = 8
// in about 5 plain steps, docs/budgets.md): only `lanes` = 2 candidate filters run at a time.
// Each runs one rung for a window of memory_s / 8, starting from the live state (x1, x2), and
// gathers its t less the live filter's t on the same samples over the window's second half: the
// first half lets it forget the live state, which otherwise flatters every candidate (it starts
// with the live filter's lag or its smoothing and takes a while to show its own; measured: with
// no burn-in a ladder of 2x steps toggled between its two middle rungs every 2 s). What a rung
// should gain over the live filter if it took over now is then a forgetting mean over its last
// ~8 windows (found_). The lanes take the rungs in turn and their windows are staggered, so no
// two windows end on one sample.
//
// After each round of the K rungs (K / lanes windows; memory_s / 4 for K = 4), half-way between
// two window ends, the rung with the largest gain is compared with the live filter: if it is
// better by more than margin times the live error in two rounds in a row, the live filter takes
// its F (a switch) and the ladder is re-centred on it. A switch is bumpless: the new live filter
// starts from the old one's state (x1, x2), so the output does not jump (its next step moves by
// at most |T x2| + alpha c, as any step of (21) does); what was found for the old ladder and the
// windows still running are dropped, and the live error is gathered again, so that a rung must
// win again on the new F.
//
// Assumptions and limits: the noise is white (the offline tuner's lag-1 correction for correlated
// noise is not made here), alpha stays as given, the ladder cannot leave [F_min, F_max], and the
// first epoch (memory_s / 4) scores nothing (the noise estimate settles). Cost per sample: 3
// filter steps (live and 2 lanes), 3 score terms, the noise estimate; a window's start builds one
// Filter, a switch another. step(u, dt) with dt != T steps every filter over dt and scores nothing.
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
  // Candidate filters stepped at once: the cost per sample does not grow with K.
  static constexpr size_t lanes = 2;

  // Starts at rest at zero with F = p.start.F, as Filter does. Params that check() refuses give
  // an inert filter (status.hpp): it stays at 0 and never switches.
  constexpr explicit AutoFilter(const AutoParams<R>& p) : p_(p), status_(check(p)) {
    if (status_ != Status::ok) return;
    F_ = p.start.F;
    live_ = Filter<R>{p.start};
    gain_ = p.start.T / p.memory_s;
    epoch_ = uint32_t(p.memory_s / p.start.T / R(4));
    // Windows of an eighth of the memory (half an epoch), a lane's window ending every part_
    // samples: a round of the K rungs takes K / lanes windows.
    part_ = epoch_ / uint32_t(2 * lanes) > 0u ? epoch_ / uint32_t(2 * lanes) : 1u;
    mid_ = (part_ + 1u) / 2u;
    burn_ = part_ * lanes / 2u;
    inv_window_ = R(1) / R(part_ * lanes);
    half_step_ = detail::sqrt(p.ratio);
    recentre();
    for (size_t i = 0; i < lanes; ++i) start_window(lanes_[i]);
  }

  static constexpr Status check(const AutoParams<R>& p) { return qsmf::check(p); }
  constexpr Status status() const { return status_; }

  constexpr R step(R u) {
    if (!detail::within(u, max_sample<R>) || status_ != Status::ok) {
      if (!detail::within(u, max_sample<R>)) detail::sat_inc(rejected_);
      return live_.value();
    }
    const bool scored = observe(u);
    const R v = live_.state().v;
    live_.step(u);
    R t_live = R(0);
    if (scored) {
      t_live = sure_term(live_, v, u);
      weight_ += gain_ * (R(1) - weight_);
      score_ += gain_ * (t_live - score_);
    }
    for (size_t i = 0; i < lanes; ++i) {
      Lane& l = lanes_[i];
      const R vl = l.f.state().v;
      l.f.step(u);
      if (scored && ++l.age > burn_) {
        l.diff += sure_term(l.f, vl, u) - t_live;
        ++l.scored;
      }
    }
    schedule();
    return live_.value();
  }

  // A step over dt seconds (timestamps): every filter steps over dt; dt == T is step(u).
  constexpr R step(R u, R dt) {
    if (dt == p_.start.T) return step(u);
    if (status_ != Status::ok) return live_.value();
    const uint32_t before = live_.rejected();
    live_.step(u, dt);
    if (live_.rejected() != before) detail::sat_inc(rejected_);
    for (size_t i = 0; i < lanes; ++i) lanes_[i].f.step(u, dt);
    have_ = 0;  // the second difference needs equal periods: start it again
    return live_.value();
  }

  constexpr R value() const { return live_.value(); }
  constexpr R derivative() const { return live_.derivative(); }
  constexpr uint32_t rejected() const { return rejected_; }
  static constexpr uint32_t saturated() { return 0; }
  constexpr uint32_t switches() const { return switches_; }
  // The live tuning: F as chosen now, alpha and T as given.
  constexpr Params<R> params() const { return Params<R>{F_, p_.start.alpha, p_.start.T}; }
  // Candidate j's F now (j < K), for reports.
  constexpr R candidate_F(size_t j) const {
    return j < K && status_ == Status::ok ? rung_[j] : R(0);
  }
  // The running estimates, for reports: the noise variance s2 and the live filter's error.
  constexpr R noise_variance() const { return s2_; }
  constexpr R live_error() const { return weight_ > R(0) ? score_ / weight_ - s2_ : R(0); }

  // As Filter::reset: every filter takes (x1, x2); the tuning and the scores stay.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;
    live_.reset(x1, x2);
    for (size_t i = 0; i < lanes; ++i) lanes_[i].f.reset(live_.value(), live_.derivative());
    have_ = 0;
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

 private:
  // A candidate filter in its evaluation window: it started from the live state at the window's
  // start and gathers its SURE terms less the live filter's on the same samples.
  struct Lane {
    Filter<R> f{Params<R>{}};  // inert until set
    R diff = R(0);
    uint32_t scored = 0;  // samples scored in this window
    uint32_t age = 0;     // samples since the window started
    uint32_t rung = 0;    // which candidate
    uint32_t ladder = 0;  // the ladder it belongs to: a switch makes running windows void
  };
  // What the windows found for one rung: a forgetting mean, per scored sample, of its SURE terms
  // less the live filter's (the mean is sum / weight; both start at 0).
  struct Found {
    R sum = R(0);
    R weight = R(0);
  };

  // Stein's unbiased risk estimate of the step just taken, less its constant -s2.
  constexpr R sure_term(const Filter<R>& f, R v_before, R u) const {
    const R d = f.value() - u;
    const R D = detail::step_sensitivity(f.coeffs(), v_before, f.state().v).D;
    return d * d + R(2) * s2_ * D;
  }

  // The noise estimate and the mask, from the sample and the live filter's prediction; true when
  // the sample is scored.
  constexpr bool observe(R u) {
    const R pred = live_.value() + live_.state().v;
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
    if (seen_ < epoch_) {  // the first epoch: the noise estimate settles, nothing is scored
      ++seen_;
      return false;
    }
    return !masked;
  }

  // The sample clock of the windows. Every part_ samples one lane's window ends (the lanes take
  // turns, so each window is lanes * part_ samples long and no two end on the same sample), and
  // every K window ends (an epoch) the candidates are judged, half-way between two window ends:
  // the costly samples never coincide.
  constexpr void schedule() {
    ++tick_;
    if (tick_ == mid_ && judge_) {
      judge_ = false;
      decide();
    }
    if (tick_ < part_) return;
    tick_ = 0;
    Lane& l = lanes_[turn_];
    turn_ = turn_ + 1u == lanes ? 0u : turn_ + 1u;
    end_window(l);
    start_window(l);
    if (++ends_ >= K) {
      ends_ = 0;
      judge_ = true;
    }
  }

  constexpr void end_window(const Lane& l) {
    if (l.ladder != ladder_ || l.scored == 0) return;  // from before a switch, or all masked
    // Forgetting over about 8 windows of each rung (a quarter of memory_s / T scored samples;
    // it spans K / 4 times memory_s).
    Found& f = found_[l.rung];
    f.sum += R(0.125) * (l.diff * inv_window_ - f.sum);
    f.weight += R(0.125) * (R(l.scored) * inv_window_ - f.weight);
  }

  constexpr void start_window(Lane& l) {
    l.rung = next_;
    next_ = next_ + 1u == K ? 0u : next_ + 1u;
    l.f = Filter<R>{Params<R>{rung_[l.rung], p_.start.alpha, p_.start.T}};
    l.f.reset(live_.value(), live_.derivative());
    l.diff = R(0);
    l.scored = 0;
    l.age = 0;
    l.ladder = ladder_;
  }

  constexpr void decide() {
    size_t best = K;
    R best_gain = R(0);
    for (size_t j = 0; j < K; ++j) {
      if (!(found_[j].weight > R(0))) continue;
      const R g = found_[j].sum / found_[j].weight;  // its error less the live one's
      if (best == K || g < best_gain) {
        best = j;
        best_gain = g;
      }
    }
    const R live_mse = live_error();
    const bool wins = best < K && live_mse > R(0) && best_gain < -p_.margin * live_mse;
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
    const R x1 = live_.value(), x2 = live_.derivative();
    F_ = rung_[best];
    live_ = Filter<R>{Params<R>{F_, p_.start.alpha, p_.start.T}};
    live_.reset(x1, x2);
    score_ = R(0);  // the live error is gathered again, for the new F
    weight_ = R(0);
    detail::sat_inc(switches_);
    streak_ = 0;
    ++ladder_;
    recentre();
  }

  // The ladder around the live F: rung j at F x ratio^(j - (K-1)/2), within [F_min, F_max]; what
  // was found for the old ladder is forgotten, so that a rung must win again.
  constexpr void recentre() {
    R f = F_;
    for (size_t i = 0; i + 1 < K; ++i) f = f / half_step_;  // F ratio^(-(K-1)/2)
    for (size_t j = 0; j < K; ++j) {
      rung_[j] = f < p_.F_min ? p_.F_min : (f > p_.F_max ? p_.F_max : f);
      f = f * half_step_ * half_step_;
      found_[j] = Found{};
    }
    next_ = 0;
  }

  AutoParams<R> p_;
  Status status_;
  Filter<R> live_{Params<R>{}};
  Lane lanes_[lanes] = {};
  R rung_[K] = {};
  Found found_[K] = {};
  R score_ = R(0);   // the live filter's forgetting sum of SURE terms (without -s2)
  R weight_ = R(0);  // the weight score_ has gathered: 1 - (1 - g)^(scored samples)
  R F_ = R(0);
  R gain_ = R(0);
  R half_step_ = R(1);
  R inv_window_ = R(0);
  R s2_ = R(0);
  R acc_e_ = R(0);  // forgetting sums of the clipped |e| and |r|; their means are acc / w_obs_
  R acc_r_ = R(0);
  R w_obs_ = R(0);
  R u1_ = R(0);
  R u2_ = R(0);
  uint32_t epoch_ = 1;
  uint32_t part_ = 1;
  uint32_t mid_ = 1;
  uint32_t burn_ = 0;
  uint32_t tick_ = 0;
  uint32_t turn_ = 0;
  uint32_t ends_ = 0;
  uint32_t next_ = 0;
  uint32_t ladder_ = 0;
  uint32_t seen_ = 0;
  uint32_t have_ = 0;
  uint32_t masked_run_ = 0;
  uint32_t streak_ = 0;
  size_t streak_index_ = 0;
  uint32_t switches_ = 0;
  uint32_t rejected_ = 0;
  bool judge_ = false;
};

}  // namespace qsmf
