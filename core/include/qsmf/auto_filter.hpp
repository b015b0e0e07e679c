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
// running mean first, so that an impulse moves it by little, and taken only where none of its
// three samples is flagged.
//
// Impulses, as the offline tuner scores them: a sample that lies more than 5 running mean
// absolute deviations from an anchor's prediction is a suspect, for at most 8 scored samples in
// a row (32 for search = hill). The anchor is the live filter's prediction x1 + T x2 while the
// live filter agrees with it, and else a small alpha-beta tracker of the samples kept, which
// coasts through suspects: impulses do not move it, though a high F's prediction sits on a burst
// after its first sample.
// A suspect's terms wait, both ways (as a reading, SURE; as an impulse, (x1 - anchor)^2 + s2:
// against the level the impulse hides, as the offline tuner scores a masked sample against its
// interpolated median), until the run ends: back near the anchor within those samples, it was
// an impulse; still away, a move or a new level, and its samples were readings. Without this the
// scores drove F to F_max on dense bursts and false echoes (11-23 times the offline tuner's
// error, docs/tuning.md "Self-tuning"): a filter that follows a burst looked like one that
// filters well.
//
// Evaluation windows, so that the cost per sample does not grow with K (a Cortex-M4F runs K = 4
// and K = 8 alike, docs/budgets.md): only `lanes` = 2 candidate filters run at a time. Each runs
// one rung for a window of memory_s / 8, starting from the live state (x1, v: every filter here
// has the same T, so the state is handed over as it is; from the anchor's where an impulse has
// thrown the live filter off it, since the way back alone would flatter a candidate that follows
// everything: on false echoes such windows switched F up by decades), and gathers its t less the live filter's t on the same samples
// over the window's last three quarters: the first quarter lets it forget the live state, which
// otherwise flatters every candidate (it starts with the live filter's lag or its smoothing and
// takes a while to show its own; measured: with no burn-in a ladder of 2x steps toggled between
// its two middle rungs every 2 s; with half a window of burn-in K = 8 reached 1.107 of the best
// fixed F's RMSE at worst in test_auto_filter.cpp, with a quarter 1.066). What a rung should gain over the live filter if it took over now is
// then a forgetting mean over its last ~8 windows (found_). The lanes take the rungs in turn.
//
// Every sample steps all three filters; the scores (the noise estimate, the mask, the t terms)
// are computed on the even samples only, and the bookkeeping on the odd ones: a window's end and
// the next one's start, the judgement (one rung per odd sample) and a switch, each on an odd
// sample of its own. So no sample pays for two of them (K = 8's judgement would otherwise cost
// about 70 instructions on top of a scored sample). Scoring half the samples costs accuracy where
// the ladder is fine: K = 8 at ratio 2 in test_auto_filter.cpp reached 1.034 of the best fixed
// F's RMSE at worst scoring every sample (half a window of burn-in), 1.107 scoring every other,
// 1.066 with the burn-in a quarter; K = 4 at ratio 4 stayed at 1.043.
//
// After each round of the K rungs (K / lanes windows; memory_s / 4 for K = 4) the rung with the
// largest gain is compared with the live filter: if it is better by more than margin times the
// live error in two rounds in a row, on the same side of the live F, the live filter takes the
// F of the nearer of the two winners (a switch) and the ladder is
// re-centred on it. A switch is bumpless: the live state stays and only the step's terms change,
// so the output does not jump (the next step moves by at most |T x2| + alpha c, as any step of
// (21) does); what was found for the old ladder and the windows still running are dropped, and
// the live error is gathered again, so that a rung must win again on the new F.
//
// The scores are slow by design (a round is memory_s / 4 at K = 4), and a lag has no bound: a
// filter whose F a long rest drove down lags the next motion by seconds until two rounds agree.
// So a lag guard watches the live filter's residuals: 16 scored samples in a row beyond their
// usual size (the mask's mean absolute deviation) and of one sign, suspects among them,
// raise the live F to the second rung above it (x ratio^1.5: 8 at the default ratio 4) at once,
// and again 16 scored samples later while the lag lasts. Measured on the changing recordings of
// docs/tuning.md ("Self-tuning"), 12 seeds: a drift at rest then fast moves went from 21.6 to 4.2
// times each regime's own best (below the best single fixed tuning's 5.9), ultrasonic moves with
// late dropouts from 1.42 to 1.31; jumping further (the third rung above, or the top one) was
// worse. (A forgetting mean of the residuals, the first guard, kept one large residual, a low
// F's way back from a burst, for the whole window, and raised F six times in 6 s on dense bursts.)
//
// The objective derivative scores x2 instead, with a delay and no Stein term: x2(k) against the
// slope at k of a quadratic fitted to block means of later readings only (step_derivative;
// reference_block() B readings a block, chosen so that the reference's variance is at most a
// quarter of the live x2's error), whose noise is independent of x2(k)'s, so that the score
// expects x2's mean square error plus a constant common to every filter (up to the reference's
// bias, the signal's third derivative times (B T)^2; tests/core/test_auto_filter_derivative.cpp).
// Its lag guard is off (x2's best F lags x1 by far more than the guard allows). Measured on a
// sine under noise (that test): from 100x above and 10x below the best fixed F for x2 it ends
// within 1.08 of that filter's x2 RMSE; from 100x below it can stay low (x2's error is flat in F
// where the filter cannot follow the signal at all, x2 near 0: no rung near it is better).
//
// adapt_alpha: two more candidates, rungs K and K + 1, the live F scaled with alpha (F alpha' /
// alpha: the best F grows about as alpha does) at half and twice the live alpha, within [1, 8];
// a round is then K + 2 windows. Measured (docs/tuning.md, "Self-tuning"), it does not help yet:
// 1.20 against 1.16 the offline tuner's error on the stationary classes, 1.44 against 1.32 each
// regime's best on the changing ones (at the live F unscaled: 1.21 and 1.44).
//
// Assumptions and limits: the noise is white (the offline tuner's lag-1 correction for correlated
// noise is not made here), alpha stays as given unless adapt_alpha, the ladder cannot leave [F_min, F_max], and the
// first epoch (memory_s / 4) scores nothing (the noise estimate settles). A switch takes effect
// after the sample that made it. step(u, dt) with dt != T steps every filter over dt and scores
// nothing (with jittered timestamps on every sample it never adapts).
//
// search = hill (AutoSearch::hill, value objective, alpha fixed): instead of the ladder, the two
// lanes run for as long as they are not beaten, at F / s and F x s around the live F, and are
// compared with the live filter on every scored sample since they started (after a burn-in of a
// 32nd of the memory): paired over the same readings, so a rare burst counts for every filter
// alike, where the ladder compares each rung on its own windows. Once a lane has been scored for
// a quarter of the memory and beats the live error by the margin, the live F takes its F
// (bumpless, as above) and both lanes start again around it. The step s starts at `ratio`, is
// squared after a switch the same way as the last (up to 64: from a start three decades off, four
// switches) and square-rooted after one the other way (down to sqrt 2); the lower lane steps down
// by at most `ratio` (too low an F lags without bound); when both lanes have been scored for a
// whole memory and neither wins, s is square-rooted too (the best F lies between them). At sqrt 2
// the lanes then take turns between that fine pair and a wide probe, F / 16 and F x sqrt 2,
// which must win by 4 times the margin: above the best F the error flattens out
// where the filter passes the noise, and there a step of sqrt 2 sees no slope (heavy tails
// stayed at 650 times the best F, 4.95 times the offline tuner's error); the larger margin,
// because a rest favours a far lower F whose lag shows only at the next move. The lag
// guard raises F 8 times at once and starts the steps again at `ratio`; it ignores the live
// filter's way back after an impulse, and a CUSUM of the residuals' signs finds the smaller lags
// a run misses where no impulse came for half the memory. The noise estimate forgets 4 times
// faster than the scores, and a run of suspects may last 32 scored samples. Measured on 24 seeds
// (docs/tuning.md, "Self-tuning"): recommended stationary classes 1.06 the offline tuner's error
// (median), changing classes 1.16 each regime's best, below the best single fixed tuning on 3
// classes of 5; the ladder gives 1.18 and 1.34. K is unused by it.
#include <stddef.h>
#include <stdint.h>

#include "qsmf/detail/derivative_reference.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/float_ops.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/params.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

// What the scores estimate: the error of the value x1, or of the derivative x2.
enum class AutoObjective : uint8_t { value, derivative };
// How the candidates are chosen: a ladder of K rungs taken in turns, or two lanes beside the live
// F that climb towards the better side (see the header's comment, "search = hill"); automatic,
// the default: hill where it can (the objective value at a fixed alpha, where it is the better
// on every median of docs/tuning.md), else the ladder.
enum class AutoSearch : uint8_t { ladder, hill, automatic };

template <class R> struct AutoParams {
  static_assert(detail::is_floating<R>, "qsmf::AutoParams<R>: R must be float or double");
  Params<R> start;  // the first live tuning (F, alpha, T); alpha and T stay
  R F_min;          // the range the live F may take, 0 < F_min <= start.F <= F_max
  R F_max;
  R ratio = R(4);      // the ladder's step in F, > 1
  R memory_s = R(10);  // the scores' time constant in s, at least 8 T
  R margin = R(0.05);  // a candidate must be this much better (0 <= margin < 1)
  AutoObjective objective = AutoObjective::value;
  bool adapt_alpha = false;  // also choose alpha, start.alpha x 2^i in [1, 8] (float only)
  AutoSearch search = AutoSearch::automatic;  // hill: the objective value, alpha fixed
};

// Where the front ends start an AutoFilter given only its range. For the value, 7/8 of the way
// from F_min to F_max on a log scale (three square roots, no libm): high, because too high an F
// costs at most the noise it passes, too low a lag without bound: on the changing recordings of
// docs/tuning.md ("Self-tuning") a start in the middle of the range was ten times worse than one
// up here. For the derivative, the middle (sqrt(F_min F_max)): x2's best F lies about two decades
// below x1's and a high F passes x2 much noise, so there is no such asymmetry; there the middle
// was 2.1 times each regime's best (median) where 7/8 up was 8.0, and 3.2 the offline tuner's on
// the stationary classes where it was 5.6.
template <class R>
constexpr R auto_start_F(R F_min, R F_max, AutoObjective objective = AutoObjective::value) {
  const R top = detail::sqrt(F_max);
  R f = detail::sqrt(F_min) * top;  // 1/2
  if (objective == AutoObjective::value) {
    f = detail::sqrt(f) * top;  // 3/4
    f = detail::sqrt(f) * top;  // 7/8
  }
  return f < F_min ? F_min : (f > F_max ? F_max : f);
}

// The alphas adapt_alpha chooses from: start.alpha x 2^i within these (1, 2, 4, 8 from 4).
template <class R> inline constexpr R auto_alpha_min = R(1);
template <class R> inline constexpr R auto_alpha_max = R(8);

template <class R> constexpr Status check(const AutoParams<R>& p) {
  const Status s = check(p.start);
  if (s != Status::ok) return s;
  using detail::float_limits;
  if (!(p.F_min > R(0) && p.F_min <= p.start.F && p.start.F <= p.F_max &&
        p.F_max <= float_limits<R>::max))
    return Status::bad_F;
  // With adapt_alpha, alpha takes values of start.alpha x 2^i within [1, 8] (the offline tuner's
  // alphas span that): the range must hold at both ends of it.
  const R a_lo = p.adapt_alpha ? auto_alpha_min<R> : p.start.alpha;
  const R a_hi = p.adapt_alpha ? auto_alpha_max<R> : p.start.alpha;
  if (check(Params<R>{p.F_min, a_lo, p.start.T}) != Status::ok ||
      check(Params<R>{p.F_max, a_hi, p.start.T}) != Status::ok)
    return Status::bad_range;
  if (p.adapt_alpha && !(p.start.alpha >= auto_alpha_min<R> && p.start.alpha <= auto_alpha_max<R>))
    return Status::bad_alpha;
  if (!(p.ratio > R(1) && p.ratio <= R(1e6))) return Status::bad_param;
  if (!(p.memory_s >= R(8) * p.start.T && p.memory_s / p.start.T <= R(1e9)))
    return Status::bad_param;
  if (!(p.margin >= R(0) && p.margin < R(1))) return Status::bad_param;
  if (p.objective != AutoObjective::value && p.objective != AutoObjective::derivative)
    return Status::bad_param;
  if (p.search != AutoSearch::ladder && p.search != AutoSearch::automatic &&
      !(p.search == AutoSearch::hill && p.objective == AutoObjective::value && !p.adapt_alpha))
    return Status::bad_param;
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
    alpha_ = p.start.alpha;
    rungs_ = p.adapt_alpha ? uint32_t(K + 2) : uint32_t(K);
    live_.k = terms(F_, alpha_);
    gain_ = R(2) * p.start.T / p.memory_s;  // per scored sample, every other one
    obs_gain_ = gain_;
    epoch_ = uint32_t(p.memory_s / p.start.T / R(4));
    // Windows of an eighth of the memory (half an epoch), a lane's window ending every part_
    // odd samples: a round of the K rungs takes K / lanes windows. A window is 4 part_ samples;
    // a quarter of it is burn-in, and the rest has 3 part_ / 2 scored samples at most.
    part_ = epoch_ / uint32_t(4 * lanes) > 0u ? epoch_ / uint32_t(4 * lanes) : 1u;
    burn_ = part_;
    inv_window_ = R(2) / R(3u * part_);
    // Rung j's F is F x ratio^(j - (K-1)/2): the factors once, so that a rung costs one multiply.
    const R half_step = detail::sqrt(p.ratio);
    R f = R(1);
    for (size_t i = 0; i + 1 < K; ++i) f = f / half_step;
    for (size_t j = 0; j < K; ++j) {
      rung_factor_[j] = f;
      f = f * half_step * half_step;
    }
    if (p.search == AutoSearch::hill || (p.search == AutoSearch::automatic &&
                                         p.objective == AutoObjective::value && !p.adapt_alpha)) {
      hill_ = true;
      step_ = p.ratio;
      // The noise estimate and the mask's usual residual forget 4 times faster than the scores
      // (a quarter of the memory): after the noise grows, an s2 still the old one makes SURE's
      // penalty 2 s2 dx1/du too small, and the lanes then favour the F that follows the noise
      // (noise-x6: F went up 10 times after the change, where its best is 2 times lower; with
      // this the changing classes went from 1.29 to 1.24 their regimes' best, the stationary
      // ones stayed at 1.07). (On the ladder it helped the changing classes as much and made
      // the stationary ones 1.24, so the ladder keeps one time constant.)
      obs_gain_ = R(4) * gain_;
      // Suspects for up to 32 scored samples (64 samples): of dense bursts of geometric length
      // (mean 5), 3 % outlast 8 scored samples and were scored as readings, which favour the F
      // that follows them (bursts-dense 1.82 the offline tuner's, worst 6.6; with 32, 1.50 and
      // 2.1; 16 and 20 gave about the same). The lag guard counts suspects, so a real move
      // still raises F after 16. (The ladder keeps 8: with 32 it gave 1.32 and 1.17 for 1.32
      // and 1.16.)
      suspect_max_ = 32u;
      // Burn-in a 32nd of the memory (a lane runs far longer than a ladder's window, so little
      // is lost by it; an eighth made the stationary classes 1.13 the offline tuner's, a
      // sixteenth 1.10); a judgement after a quarter of the memory's scored samples, the step
      // shortened after a whole memory's.
      burn_ = epoch_ / 8u;
      hill_min_ = epoch_ / 2u > 0u ? epoch_ / 2u : 1u;
      hill_max_ = 2u * epoch_;
      calm_len_ = epoch_ > thrown_len ? epoch_ : thrown_len;
      lanes_[1].rung = 1;  // lane 0 below the live F, lane 1 above
      for (size_t i = 0; i < lanes; ++i) start_lane(lanes_[i]);
      return;
    }
    for (size_t i = 0; i < lanes; ++i) start_window(lanes_[i]);
  }

  static constexpr Status check(const AutoParams<R>& p) { return qsmf::check(p); }
  constexpr Status status() const { return status_; }

  constexpr R step(R u) {
    if (!detail::within(u, max_sample<R>) || status_ != Status::ok) {
      if (!detail::within(u, max_sample<R>)) detail::sat_inc(rejected_);
      return live_.s.x1;
    }
    // Scores on every other sample and the windows' bookkeeping on the others, so that the two
    // costs never add up on one sample.
    odd_ = !odd_;
    const bool scored = !odd_ && observe(u);
    if (p_.objective == AutoObjective::derivative) return step_derivative(u);
    u2_ = u1_;
    u1_ = u;
    if (have_ < 2u) ++have_;
    if (seen_ < epoch_) ++seen_;
    const Terms t_live = step_scored(live_, u, scored);
    if (scored) {
      if (resolve_ != Resolve::none) commit_live();
      if (suspect_) {
        live_pend_.sure += t_live.sure;
        live_pend_.masked += t_live.masked;
        ++pend_n_;
      } else {
        weight_ += gain_ * (R(1) - weight_);
        score_ += gain_ * (t_live.sure - score_);
      }
    }
    for (size_t i = 0; i < lanes; ++i) {
      Lane& l = lanes_[i];
      const bool judged = scored && l.age > burn_;
      ++l.age;
      const Terms t = step_scored(l.t, u, judged);
      if (!judged) continue;
      if (resolve_ != Resolve::none) {
        l.diff += resolve_ == Resolve::impulse ? l.pend.masked : l.pend.sure;
        l.scored += l.pend_n;
        l.pend = Terms{};
        l.pend_n = 0;
      }
      if (suspect_) {
        l.pend.sure += t.sure - t_live.sure;
        l.pend.masked += t.masked - t_live.masked;
        ++l.pend_n;
      } else {
        l.diff += t.sure - t_live.sure;
        ++l.scored;
      }
    }
    if (odd_) schedule();
    return live_.s.x1;
  }

  // A step over dt seconds (timestamps): every filter steps over dt (as Filter::step(u, dt),
  // which refuses a dt its check would refuse); dt == T is step(u).
  constexpr R step(R u, R dt) {
    if (dt == p_.start.T) return step(u);
    if (status_ != Status::ok) return live_.s.x1;
    const uint32_t before = live_.s.rejected;
    qsmf::step(Coeffs<R>{params()}, live_.s, u, dt);
    if (live_.s.rejected != before) detail::sat_inc(rejected_);
    for (size_t i = 0; i < lanes; ++i) {
      Lane& l = lanes_[i];
      qsmf::step(Coeffs<R>{Params<R>{rung_F(l.rung), rung_alpha(l.rung), p_.start.T}}, l.t.s, u,
                 dt);
    }
    have_ = 0;   // the second difference needs equal periods: start it again
    clean_ = 0;  // and x2's reference its m readings
    judge_pending_ = false;
    return live_.s.x1;
  }

  constexpr R value() const { return live_.s.x1; }
  constexpr R derivative() const { return live_.s.v * live_.k.inv_T; }
  constexpr uint32_t rejected() const { return rejected_; }
  static constexpr uint32_t saturated() { return 0; }
  constexpr uint32_t switches() const { return switches_; }
  // The search it runs: ladder or hill (automatic resolved).
  constexpr AutoSearch search() const { return hill_ ? AutoSearch::hill : AutoSearch::ladder; }
  // The live tuning: F as chosen now, alpha and T as given.
  constexpr Params<R> params() const { return Params<R>{F_, alpha_, p_.start.T}; }
  // Candidate j's F now (j < K), for reports.
  constexpr R candidate_F(size_t j) const {
    return j < (hill_ ? lanes : K) && status_ == Status::ok ? rung_F(j) : R(0);
  }
  // The running estimates, for reports: the noise variance s2 and the live filter's error.
  constexpr R noise_variance() const { return s2_; }
  // (Of x1 in input units^2 for the objective value, of x2 in (input units/s)^2 for derivative.)
  constexpr R live_error() const {
    return weight_ > R(0) ? score_ / weight_ - score_constant() : R(0);
  }
  // The objective derivative's reference (step_derivative): x2 at k against the slope of a
  // quadratic through the means of ref_taps blocks of B readings, ref_gap to ref_gap + ref_taps - 1
  // blocks after k's; sum w_j^2 of its weights (per block), for reports and tests: its variance
  // is s2 w2 / (B^3 T^2) for white noise.
  static constexpr uint32_t ref_gap = 2;
  static constexpr uint32_t ref_taps = 8;
  static constexpr R reference_w2() { return ref_.w2; }
  // B, the readings per block of that reference now (1 until the first scores).
  constexpr uint32_t reference_block() const { return block_; }

  // As Filter::reset: every filter takes (x1, x2); the tuning and the scores stay.
  constexpr void reset(R x1, R x2) {
    if (status_ != Status::ok) return;
    detail::reset_state(live_.k, live_.s, x1, x2);
    for (size_t i = 0; i < lanes; ++i) take_live_state(lanes_[i].t);
    have_ = 0;
    clean_ = 0;
    judge_pending_ = false;
  }
  constexpr void reset(R u0) { reset(u0, R(0)); }

 private:
  // One filter of (21): its period terms and state. Every filter here has the same T, so v =
  // T x2 means the same for all of them and a state is handed over as it is.
  struct Track {
    detail::PeriodTerms<R> k{};
    State<R> s{};
  };
  // A candidate filter in its evaluation window: it started from the live state at the window's
  // start and gathers its SURE terms less the live filter's on the same samples.
  // A scored sample's two terms: as a reading (SURE, without -s2) and as an impulse (against
  // the level the mask's anchor puts there, plus s2); the second only for a suspect sample.
  struct Terms {
    R sure = R(0);
    R masked = R(0);
  };
  // How a run of suspect samples ended on this sample: none pending, the samples came back (an
  // impulse: its samples are scored as impulses), or stayed away for suspect_max_ (a move
  // or a new level: scored as readings).
  enum class Resolve : uint8_t { none, impulse, readings };
  struct Lane {
    Track t{};
    Terms pend{};         // the sums, less the live filter's, over the pending suspect samples
    uint32_t pend_n = 0;  // how many
    R diff = R(0);
    uint32_t scored = 0;  // samples scored in this window
    uint32_t age = 0;     // samples since the window started
    uint32_t rung = 0;    // which candidate
    uint32_t ladder = 0;  // the ladder it belongs to: a switch makes running windows void
  };
  // What the windows found for one rung of one ladder: a forgetting mean, per scored sample, of
  // its SURE terms less the live filter's (the mean is sum / weight; both start at 0), and that
  // mean (its gain over the live filter if negative). A switch starts a new ladder: Found of an
  // older one counts as empty, so that a switch need not clear K of them.
  struct Found {
    R sum = R(0);
    R weight = R(0);
    R mean = R(0);
    uint32_t ladder = 0xFFFFFFFFu;
  };

  // The terms of a step at this F (within [F_min, F_max], which check() has accepted: c and
  // (alpha + 1) c grow with F, so every F between passes too).
  constexpr detail::PeriodTerms<R> terms(R F, R alpha) const {
    return detail::period_terms(F, alpha, p_.start.T);
  }

  // One step (21) of a checked sample, the expressions of Filter's step (filter.hpp, step_with)
  // and so its bits; when `score`, also Stein's unbiased risk estimate of it, less its constant
  // -s2: (x1 - u)^2 + 2 s2 dx1/du. The step is linear in u unless the outer clamp of (21b) acts,
  // and then v' = v* = sgn(d) |v*| exactly, with dx1/du = c / (c + |v'|); a clamped step does not
  // depend on u (dx1/du = 0). (The offline tuner reads the same derivative off the step's result
  // instead: detail/step_sensitivity.hpp.)
  [[gnu::always_inline]] constexpr Terms step_scored(Track& f, R u, bool score) const {
    const R d = f.s.x1 - u;
    const R ad = detail::abs(d);
    const R m = detail::neg_vstar_magnitude(ad, detail::sqrt(f.k.half_c + ad), f.k);
    const R vn = detail::next_v(d, m, f.s.v, f.k);
    f.s.x1 = f.s.x1 + vn;
    f.s.v = vn;
    if (!score) return Terms{};
    const R e = f.s.x1 - u;
    const R vstar = d > R(0) ? m : R(0) - m;
    const R D = vn == vstar ? f.k.c / (f.k.c + detail::abs(vn)) : R(0);
    Terms t{e * e + two_s2_ * D, R(0)};
    if (suspect_) {
      // Perhaps an impulse: scored as the offline tuner scores one, against the level it hides
      // (here the anchor's prediction, which impulses do not move), plus s2 for the noise the
      // SURE terms of readings carry (so that both kinds of term estimate the MSE plus s2).
      const R a = f.s.x1 - anchor_ref_;
      t.masked = a * a + s2_;
    }
    return t;
  }

  // A run of suspect samples has ended: the live filter's score takes their terms as the run's
  // end says (one update of their mean, weighted by their number: the run is at most 32 scored
  // samples, and a forgetting gain small against 1/32 loses almost nothing by it).
  constexpr void commit_live() {
    if (pend_n_ > 0u) {
      const R sum = resolve_ == Resolve::impulse ? live_pend_.masked : live_pend_.sure;
      const R n = R(pend_n_);
      const R g = gain_ * n < R(1) ? gain_ * n : R(1);
      weight_ += g * (R(1) - weight_);
      score_ += g * (sum / n - score_);
    }
    live_pend_ = Terms{};
    pend_n_ = 0;
  }

  // Suspect samples whose terms can no longer be scored as they were gathered (a switch, a dt
  // step): dropped, for every filter.
  constexpr void drop_pending() {
    live_pend_ = Terms{};
    pend_n_ = 0;
    for (size_t i = 0; i < lanes; ++i) {
      lanes_[i].pend = Terms{};
      lanes_[i].pend_n = 0;
    }
    masked_run_ = 0;
  }

  constexpr void take_live_state(Track& t) const {
    t.s.x1 = live_.s.x1;
    t.s.v = live_.s.v;
  }

  // The noise estimate and the mask, on the scored (even) samples; true when the sample is
  // scored. A sample the mask flags is a suspect (suspect_): every filter's terms for it wait,
  // both ways (as a reading and as an impulse, against anchor_ref_), until the run of suspects ends
  // (resolve_): back within suspect_max_ scored samples, an impulse; still away, a move.
  //
  // The mask judges a sample by its distance from an anchor: a small alpha-beta tracker of the
  // samples it has kept (position gain 1/2, slope gain 1/8 per scored sample, nearly critically
  // damped), which coasts through the ones it flags. Not from the live filter's prediction: a
  // live filter with a high F follows a burst, its prediction then sits on the burst and the
  // burst's later samples look like readings; scored as readings they favour the F that follows
  // them, and the scores drove F to F_max on dense bursts and false echoes (docs/tuning.md,
  // "Self-tuning": 11-23 times the offline tuner's error). The odd sample between two scored
  // ones is judged against the anchor too, so that the live filter's state after an impulse on
  // it does not set the anchor.
  // always_inline: GCC 12 at -O2 made it a function once the mask grew (one call per scored
  // sample and its spills, on the M4F).
  [[gnu::always_inline]] constexpr bool observe(R u) {
    suspect_ = false;
    resolve_ = Resolve::none;
    if (have_ < 2) {  // after the start or a dt step: no second difference, the anchor restarts
      anchor_ = u;
      anchor_v_ = R(0);
      drop_pending();
      return false;
    }
    const R pred = live_.s.x1 + live_.s.v;  // the live filter's prediction
    const R pt = anchor_ + anchor_v_;       // the tracker's
    const R r_live = detail::abs(u - pred);
    // Forgetting means of |e| and |r|, each clipped at 3 times its mean so far (from the second
    // observation on) so that an impulse moves it little; the sums start at 0, so each mean is
    // its sum over the weight gathered (w -> 1), which keeps the first seconds unbiased (a clip
    // against a mean still rising from 0 would hold it near 0 for tens of seconds).
    w_obs_ += obs_gain_ * (R(1) - w_obs_);
    const R inv_w = R(1) / w_obs_;
    const R mean_e = acc_e_ * inv_w, mean_r = acc_r_ * inv_w;  // of the samples before
    const R limit = R(5) * mean_r;
    const bool judge = mean_r > R(0);
    const bool odd_bad = judge && detail::abs(u1_ - (anchor_ + R(0.5) * anchor_v_)) > limit;
    // The reference: the live prediction while the live filter agrees with the tracker and no
    // impulse came since the last scored sample; else the tracker's.
    const bool live_ok = !last_bad_ && !odd_bad && detail::abs(pred - pt) <= limit;
    live_ok_ = live_ok;
    const R pa = live_ok ? pred : pt;
    const R r = live_ok ? r_live : detail::abs(u - pa);
    const uint32_t run = masked_run_;  // suspects pending before this sample
    const bool masked = judge && r > limit && run < suspect_max_;
    // The second difference only of three samples none of which is flagged: an impulse in it
    // would count as noise (a third of the samples in a dense burst, enough to lift a clipped
    // mean without bound).
    if (!masked && !odd_bad && !last_bad_) {
      const R e = detail::abs(u - R(2) * u1_ + u2_);
      // (A mean of exactly 0, a quantised input at rest, clips nothing: it could never grow.)
      acc_e_ += obs_gain_ * ((e < R(3) * mean_e || !(mean_e > R(0)) ? e : R(3) * mean_e) - acc_e_);
    }
    last_bad_ = masked;
    // E|e| = sqrt(2/pi) sd(e) for Gaussian e, and Var(e) = 6 s2: s2 = (pi/2) E|e|^2 / 6.
    const R mean_e_now = acc_e_ * inv_w;
    s2_ = mean_e_now * mean_e_now * R(0.26179938779914941);
    two_s2_ = R(2) * s2_;
    mean_r_ = mean_r;  // for the objective derivative's mask of every sample
    // Updated on masked samples too (clipped), so that it follows noise that grows: it would
    // otherwise mask the new noise for good.
    acc_r_ += obs_gain_ * ((r < R(3) * mean_r || !(mean_r > R(0)) ? r : R(3) * mean_r) - acc_r_);
    if (masked) {
      // Whether the run holds a sample off the tracker too: a real impulse (below).
      const bool off_tracker = detail::abs(u - pt) > limit;
      run_off_tracker_ = run == 0u ? off_tracker : (run_off_tracker_ || off_tracker);
      anchor_ = pa;  // coasts
      ++masked_run_;
    } else if (run >= suspect_max_) {
      // A run too long for an impulse (16 samples, 64 for hill) is a move or a new level: its
      // samples were readings, and the anchor starts again here.
      resolve_ = Resolve::readings;
      anchor_ = u;
      anchor_v_ = R(0);
      masked_run_ = 0;
    } else {
      // Position from the reference (the live filter's prediction while it agrees), slope its
      // own, from its own prediction pt (a high F's slope follows the noise, and after a burst
      // its way back).
      anchor_ = pa + R(0.5) * (u - pa);
      anchor_v_ = anchor_v_ + R(0.125) * (u - pt);
      masked_run_ = 0;
    }
    // A run that came back within suspect_max_ scored samples was an impulse.
    if (!masked && resolve_ == Resolve::none && run > 0u) resolve_ = Resolve::impulse;
    anchor_ref_ = pa;
    // A lag guard: 16 scored samples in a row whose residuals from the live filter's prediction
    // keep one sign and exceed the usual size (mean_r, the anchor's: about 0.8 sigma) are a
    // motion the live F cannot follow. A lag has no bound (too high an F costs at most the noise
    // it passes), so the live F goes up a rung at once instead of waiting for the scores. (Noise
    // alone does that once in 10^10 samples; a bias of 2 sigma within about 100.) A run, not a
    // forgetting mean: one large residual, the live filter's way back from where a burst threw
    // it, held a mean up for the whole window and raised F on dense bursts six times in 6 s.
    // Suspects count too: a lagging filter's residuals soon exceed the mask's 5 deviations, and
    // ending the run on them delayed the guard by seconds after a rest (drift-then-moves worst
    // 17.7 so, 13.1 counted); a burst's run ends where the live filter's way back, of the other
    // sign, begins.
    const R d = u - pred;
    // (No usual size yet, or a quantised input at rest, whose residuals are 0: nothing to judge.)
    const int8_t sign = !(mean_r > R(0)) ? int8_t(0)
                        : d > mean_r     ? int8_t(1)
                        : d < -mean_r    ? int8_t(-1)
                                         : int8_t(0);
    lag_n_ = sign == 0 || sign != lag_sign_ ? 0u : lag_n_ + 1u;
    lag_sign_ = sign;
    if (hill_) {
      // search = hill: after an impulse the live filter's way back is a run of one sign too, and
      // on dense bursts it raised F at every other burst (2.85 the offline tuner's there, 2.13
      // without): no run counts until the live filter is back on the anchor or within its usual
      // residual, for at most 32 scored samples (a lag with impulses in it still raises). Only
      // after an impulse off the tracker too: when a lag begins, its first sample beyond the mask
      // is a suspect judged by the live prediction, and the next, judged by the tracker once the
      // live filter leaves it, ends that run as an "impulse"; that blinded the guard for 32
      // scored samples while the lag grew (ultrasonic-0cm seed 5: 8.8 the tuner's error, 3.5).
      if (resolve_ == Resolve::impulse && run_off_tracker_)
        thrown_ = thrown_len;
      else if (live_ok_ || sign == 0)
        thrown_ = 0;
      // A lag too small for a run of 16 (a bias near 1 sigma breaks the run every few samples)
      // still costs seconds after a rest: a CUSUM of the residuals' signs finds it, in half
      // units, > 0 for residuals above: 2 towards the sign of a residual beyond mean_r, 1 back
      // towards 0 for one within (so it stays near 0 unless one sign is the likelier, a bias
      // above about 0.8 sigma), raising at 32 either way (16 such residuals net): 2.5e8 scored
      // samples between false alarms for Gaussian noise, 20 for a bias of 2 sigma. Only where
      // no impulse came for half the memory (epoch_ scored samples), and only on samples the
      // live filter is on the anchor for and the mask let through: after a burst the live
      // filter is off the truth the same way for seconds, which a higher F mends at the price
      // of passing the next burst (bursts-onset 1.33 each regime's best with a wait of 32
      // scored samples, 1.20 with this one). Measured on 24 seeds (docs/tuning.md,
      // "Self-tuning"): the changing classes 1.186 -> 1.158 their regimes' best
      // (ultrasonic-late-dropouts 1.35 -> 1.20), the stationary ones 1.072 -> 1.063 the offline
      // tuner's; on seeds 25-48 1.228 -> 1.173 and 1.095 -> 1.092. On the M4F it costs 4.7
      // instructions a sample on average, 12 at most.
      if (resolve_ == Resolve::impulse) {
        calm_wait_ = calm_len_;
        drift_ = 0;
      }
      if (calm_wait_ > 0u) {
        --calm_wait_;
      } else if (live_ok_ && !masked && (sign != 0 || drift_ != 0)) {
        drift_ = cusum(drift_, sign);
        if (drift_ == drift_raise || drift_ == -drift_raise) lag_n_ = lag_run;  // a run's raise
      }
      if (thrown_ > 0u) {  // (within calm_wait_: the CUSUM waits too)
        --thrown_;
        lag_n_ = 0;
      }
    }
    if (lag_n_ >= lag_run && seen_ >= epoch_ && lag_guarded() && switch_to_ == none &&
        F_ < p_.F_max) {
      switch_to_ = hill_ ? hill_raise : K / 2 + 1;
      lag_n_ = 0;
      drift_ = 0;
    }
    suspect_ = masked;
    return seen_ >= epoch_;  // the first epoch: the noise estimate settles
  }

  // The sample clock of the windows, on the odd samples (the even ones score). Every part_ odd
  // samples one lane's window ends (the lanes take turns, so each window is 2 lanes part_
  // samples long and no two end on the same sample), and every K window ends (a round) the
  // candidates are judged half-way between two window ends, and a switch made on the odd sample
  // after: the costly samples never coincide.
  constexpr void schedule() {
    if (hill_) return hill_schedule();
    ++tick_;
    const bool ends = tick_ >= part_;
    if (!ends || part_ < 3u) {  // (with windows this short, the samples cannot be kept apart)
      if (switch_to_ < none) {
        switch_to(switch_to_);
        switch_to_ = none;
      } else if (scan_ < rungs_) {
        scan_one();
      }
    }
    if (!ends) return;
    tick_ = 0;
    Lane& l = lanes_[turn_];
    turn_ = turn_ + 1u == lanes ? 0u : turn_ + 1u;
    end_window(l);
    start_window(l);
    if (++ends_ >= rungs_) {  // a round: judge it over the next rungs_ odd samples
      ends_ = 0;
      scan_ = 0;
      scan_best_ = none;
    }
  }

  // search = hill, on the odd samples: a switch the lag guard or the last judgement asked for;
  // else every part_ odd samples, the judgement of the two lanes against the live filter.
  constexpr void hill_schedule() {
    if (switch_to_ < none) {
      const size_t j = switch_to_;
      switch_to_ = none;
      switch_to(j);  // to the F the lane had, before its step changes
      wide_ = false;
      if (j < lanes) {
        // The same way as the last switch: take longer steps; the other way: shorter.
        const int8_t dir = j == 0 ? int8_t(-1) : int8_t(1);
        if (dir == last_dir_)
          step_ = step_ * step_ > hill_step_max ? hill_step_max : step_ * step_;
        else
          shorten_step();
        last_dir_ = dir;
      } else {
        // The lag guard's raise: the steps that led here were too long the other way; start
        // again from the first step (on dense bursts a step of 64 right after a raise took F
        // up 64 times).
        if (step_ > p_.ratio) step_ = p_.ratio;
        last_dir_ = 0;
      }
      for (size_t i = 0; i < lanes; ++i) start_lane(lanes_[i]);
      return;
    }
    if (++tick_ < part_) return;
    tick_ = 0;
    const R live_mse = live_error();
    size_t best = none;
    R best_gain = R(0);
    bool both_long = true;
    for (size_t i = 0; i < lanes; ++i) {
      const Lane& l = lanes_[i];
      if (l.scored < hill_max_) both_long = false;
      if (l.scored < hill_min_) continue;
      const R g = l.diff / R(l.scored);
      if (best == none || g < best_gain) best = i, best_gain = g;
    }
    // The wide probe's lower lane must win by more (the header's comment).
    const R need = wide_ && best == 0 ? R(4) * p_.margin : p_.margin;
    if (best != none && live_mse > R(0) && best_gain < -need * live_mse) {
      switch_to_ = best;  // on the next odd sample
      return;
    }
    if (!both_long) return;
    // (A step square-rooted down to sqrt 2 may round a little above it.)
    if (step_ > hill_step_min * R(1.0001))  // neither side better: the best F lies between
      shorten_step();
    else  // at the finest step: the wide probe and the fine pair take turns
      wide_ = !wide_;
    for (size_t i = 0; i < lanes; ++i) start_lane(lanes_[i]);
  }

  // One step of the lag CUSUM (the comment in observe()); it stops at +-drift_raise, where the
  // guard raises, so that a raise it cannot make (F at F_max) leaves no count to unwind.
  static constexpr int8_t cusum(int8_t s, int8_t sign) {
    const int t = sign == 0 ? (s > 0 ? s - 1 : (s < 0 ? s + 1 : 0)) : s + 2 * sign;
    return int8_t(t > drift_raise ? drift_raise : (t < -drift_raise ? -drift_raise : t));
  }
  static constexpr int8_t drift_raise = 32;
  static constexpr uint32_t lag_run = 16;     // the lag guard's run: one-signed residuals in a row
  static constexpr uint32_t thrown_len = 32;  // scored samples it ignores after an impulse

  constexpr void shorten_step() {
    step_ = detail::sqrt(step_);
    if (step_ < hill_step_min) step_ = hill_step_min;
  }

  constexpr void end_window(const Lane& l) {
    if (l.ladder != ladder_ || l.scored == 0) return;  // from before a switch, or all masked
    // Forgetting over about 8 windows of each rung (a quarter of memory_s / T scored samples;
    // it spans K / 4 times memory_s).
    Found& f = found_[l.rung];
    if (f.ladder != ladder_) f = Found{R(0), R(0), R(0), ladder_};
    f.sum += R(0.125) * (l.diff * inv_window_ - f.sum);
    f.weight += R(0.125) * (R(l.scored) * inv_window_ - f.weight);
    f.mean = f.sum / f.weight;
  }

  constexpr void start_window(Lane& l) {
    l.rung = next_;
    next_ = next_ + 1u == rungs_ ? 0u : next_ + 1u;
    start_lane(l);
  }

  // A lane starts (again) at its rung's F and alpha: the ladder's at each window, the hill's
  // after each switch and each shorter step.
  constexpr void start_lane(Lane& l) {
    l.t.k = terms(rung_F(l.rung), rung_alpha(l.rung));
    if (live_ok_) {
      take_live_state(l.t);
    } else {
      // The live filter is off the anchor (an impulse threw it, and a low F takes tens of
      // samples back): a candidate started there would gain on it by the way back alone, most
      // of all one that follows everything, so it starts on the anchor instead.
      l.t.s.x1 = anchor_ + R(0.5) * anchor_v_;
      l.t.s.v = R(0.5) * anchor_v_;
    }
    l.diff = R(0);
    l.scored = 0;
    l.age = 0;
    l.pend = Terms{};
    l.pend_n = 0;
    l.ladder = ladder_;
  }

  // One rung of the judgement: the rung with the largest gain so far (its error less the live
  // one's is most negative), one rung per odd sample so that K = 8 costs no more than K = 4.
  constexpr void scan_one() {
    const Found& f = found_[scan_];
    if (f.ladder == ladder_ && (scan_best_ == none || f.mean < scan_gain_)) {
      scan_best_ = scan_;
      scan_gain_ = f.mean;
    }
    if (++scan_ == rungs_) decide(scan_best_, scan_gain_);
  }

  constexpr void decide(size_t best, R best_gain) {
    const R live_mse = live_error();
    const bool wins = best < rungs_ && live_mse > R(0) && best_gain < -p_.margin * live_mse;
    if (!wins) {
      streak_ = 0;
      return;
    }
    // Two rounds in a row won on the same side of the live F: switch, on the next odd sample,
    // to the nearer of the two winners. (Not only the same rung twice: where several rungs are
    // far better, which of them scores best flips from round to round with the impulses each
    // window saw, and on false echoes a filter that followed them stayed live for 7 s with
    // every rung below it 30-70 times better.)
    // (An alpha rung, adapt_alpha's, is a side of its own: the same rung twice.)
    const bool below = best < K / 2;
    if (streak_ == 0 || side(best) != side(streak_index_)) {
      streak_ = 1;
      streak_index_ = best;
      return;
    }
    streak_ = 0;
    switch_to_ = best >= K ? best
                 : below   ? (best > streak_index_ ? best : streak_index_)
                           : (best < streak_index_ ? best : streak_index_);
  }

  // A switch, bumpless: the state stays; only the terms change.
  constexpr void switch_to(size_t best) {
    const R F = rung_F(best), alpha = rung_alpha(best);
    F_ = F;
    alpha_ = alpha;
    live_.k = terms(F_, alpha_);
    score_ = R(0);  // the live error is gathered again, for the new F
    weight_ = R(0);
    detail::sat_inc(switches_);
    drop_pending();
    ++ladder_;  // the ladder is re-centred on the new F; what was found for the old is dropped
    next_ = 0;
  }

  // The objective derivative (step() on a checked sample, after observe()): x2 scored with a
  // delay against a reference made of later readings only. The readings are taken in blocks of B
  // samples (B odd); after a block ends, on the first even sample (unless a newer block has ended
  // by then: with B = 1 every other block), x2(k) at the centre k of the block 9 blocks back is
  // judged against the slope at k of the least-squares quadratic through the means of the last 8
  // blocks (offsets 2..9 blocks from k: detail/derivative_reference.hpp). Its noise is
  // independent of x2(k)'s for white noise (and for noise correlated over less than the gap,
  // B + (B + 1) / 2 samples), so E (x2 - ref)^2 = MSE(x2) + Var(ref) + (a bias term from the
  // signal's third derivative), and the ranking needs no Stein term. B sets the reference's noise
  // against its bias (ref_block()), chosen again at each switch. Masked samples: as observe()
  // masks (more than 5 mean residuals off the live prediction, in runs of at most 16), but on
  // every sample; a block that holds one makes the next 10 judgements void.
  // (Out of line, and step_scored always inline: the value's step then stays as it was but for
  // the dispatch; still, on the Cortex-M4F the objective value went from 248.8 to 255.6
  // instructions a sample on average, 338 to 349 at most, before the impulse anchor:
  // docs/budgets.md.)
  [[gnu::noinline]] constexpr R step_derivative(R u) {
    const R r = detail::abs(u - (live_.s.x1 + live_.s.v));
    const bool masked = mean_r_ > R(0) && r > R(5) * mean_r_ && d_masked_run_ < 16u;
    // A run that long is a change of level (or a lag) rather than impulses: its blocks count as
    // clean, else a filter lagging by more than the mask would never be judged again.
    if (!masked && d_masked_run_ >= 16u) {
      block_dirty_ = false;
      clean_ = hist_len;
    }
    d_masked_run_ = masked ? d_masked_run_ + 1u : 0u;
    u2_ = u1_;
    u1_ = u;
    if (have_ < 2u) ++have_;
    if (seen_ < epoch_) ++seen_;
    step_scored(live_, u, false);
    for (size_t i = 0; i < lanes; ++i) {
      step_scored(lanes_[i].t, u, false);
      ++lanes_[i].age;
    }
    if (seen_ >= epoch_ && ladder_ != hist_ladder_) {  // the first scores, or a switch
      hist_ladder_ = ladder_;
      live_age_ = 0;
      const uint32_t B = ref_block();
      judged_per_ = B == 1u ? 2u : B;             // samples between judgements
      d_gain_ = gain_ * R(judged_per_) * R(0.5);  // gain_ is per scored sample, every other one
      if (d_gain_ > R(0.5)) d_gain_ = R(0.5);
      if (B != block_) {
        block_ = B;
        inv_block_ = R(1) / R(B);
        clean_ = 0;
        block_n_ = 0;
        block_acc_ = R(0);
        judge_pending_ = false;
      }
    }
    if (live_age_ <= ref_span()) ++live_age_;
    block_dirty_ = block_dirty_ || masked;
    block_acc_ += u;
    ++block_n_;
    if (block_n_ == (block_ + 1u) / 2u) {  // the block's centre: x2 waits to be judged
      const R inv_T = live_.k.inv_T;
      hist_[0][hist_pos_] = live_.s.v * inv_T;
      for (size_t i = 0; i < lanes; ++i) hist_[1 + i][hist_pos_] = lanes_[i].t.s.v * inv_T;
    }
    if (block_n_ == block_) end_block();
    if (judge_pending_ && !odd_) {
      judge();
      judge_pending_ = false;
    }
    if (odd_) schedule();
    return live_.s.x1;
  }

  static constexpr uint32_t hist_len = ref_gap + ref_taps;  // blocks from the judged to the last

  constexpr void end_block() {
    const R mean = block_acc_ * inv_block_;
    means_[means_pos_] = mean;
    means_[means_pos_ + ref_taps] = mean;
    means_pos_ = means_pos_ + 1u == ref_taps ? 0u : means_pos_ + 1u;
    clean_ = block_dirty_ ? 0u : (clean_ < hist_len ? clean_ + 1u : clean_);
    block_dirty_ = false;
    block_acc_ = R(0);
    block_n_ = 0;
    hist_pos_ = hist_pos_ + 1u == hist_len ? 0u : hist_pos_ + 1u;  // now the judged block's
    // Judged on the first even sample from here (the odd ones keep the windows' bookkeeping, as
    // for the value), unless a newer block has ended by then (B = 1: every other block).
    judge_pending_ = seen_ >= epoch_ && clean_ >= hist_len && live_age_ > ref_span();
  }

  constexpr void judge() {
    R ref = R(0);
    const R* m = means_ + means_pos_;  // the oldest of the last ref_taps blocks first
    for (uint32_t j = 0; j < ref_taps; ++j) ref += ref_.w[j] * m[j];
    ref = ref * inv_block_ * live_.k.inv_T;
    const R e_live = hist_[0][hist_pos_] - ref;
    const R t_live = e_live * e_live;
    weight_ += d_gain_ * (R(1) - weight_);
    score_ += d_gain_ * (t_live - score_);
    last_mse_ = score_ / weight_ - score_constant();
    for (size_t i = 0; i < lanes; ++i) {
      Lane& l = lanes_[i];
      if (l.age <= burn_ + ref_span()) continue;  // its x2(k) from before its burn-in ended
      const R e = hist_[1 + i][hist_pos_] - ref;
      l.diff += (e * e - t_live) * R(judged_per_);  // as if each sample it stands for were scored
      l.scored += judged_per_;
    }
  }

  // Samples from a judged x2 to its judgement, at most.
  constexpr uint32_t ref_span() const { return (hist_len + 1u) * block_; }

  // B: the reference's variance s2 w2 / (B^3 T^2) at most a quarter of the live x2's mean square
  // error as last scored (the smallest such B, so that the reference's bias, which grows as B^2,
  // stays small), odd; before any score, half of the filter's time scale sqrt(sigma / F). At most
  // a fifth of a lane's window (4 part_ samples) from x2(k) to its judgement.
  constexpr uint32_t ref_block() const {
    const uint32_t top = (4u * part_) / (5u * (hist_len + 1u));
    uint32_t B = 1;
    const R mse = last_mse_;
    if (mse > R(0)) {
      const R need = s2_ * ref_.w2 * live_.k.inv_T * live_.k.inv_T / (R(0.25) * mse);
      while (2u * B + 1u <= top && R(B) * R(B) * R(B) < need) B = 2u * B + 1u;
      return B;
    }
    const R b = R(0.5) * detail::sqrt(detail::sqrt(s2_) / F_) * live_.k.inv_T;
    B = b < R(1) ? 1u : (b > R(top) ? top : uint32_t(b));
    return B % 2u == 1u ? B : B + 1u;
  }

  // The lag guard serves the value: x2's best F lags x1 by far more than the value's does (on a
  // sine under noise, 68 times lower in F), and the guard, raising F at the first one-signed
  // residuals after a switch down, undid every such switch (measured in
  // test_auto_filter_derivative.cpp).
  constexpr bool lag_guarded() const { return p_.objective == AutoObjective::value; }

  // What live_error() subtracts: SURE's -s2 for the value; the reference's variance for x2.
  constexpr R score_constant() const {
    if (p_.objective != AutoObjective::derivative) return s2_;
    return s2_ * inv_block_ * ref_.w2 * inv_block_ * inv_block_ * live_.k.inv_T * live_.k.inv_T;
  }

  // Rung j of the ladder around the live F: F x ratio^(j - (K-1)/2), within [F_min, F_max];
  // with adapt_alpha, rungs K and K + 1 are the live F at half and twice the live alpha (within
  // [1, 8]: at an end, the live alpha itself, which cannot win).
  constexpr R rung_F(size_t j) const {
    if (hill_) {
      // Down by at most `ratio` a switch, however long the step up has grown: too low an F
      // costs a lag without bound, and a rest favours one (false echoes on chair moves: F went
      // from 37 to 0.04 in two switches, of 16 and 64, and lagged the next move; 7.6 times the
      // offline tuner's error, 1.17 with this).
      const R down = wide_ ? hill_wide : (step_ > p_.ratio ? p_.ratio : step_);
      const R f = j == 0 ? F_ / down : (j == 1 ? F_ * step_ : F_ * R(8));
      return f < p_.F_min ? p_.F_min : (f > p_.F_max ? p_.F_max : f);
    }
    const R f = j < K ? F_ * rung_factor_[j] : F_ * rung_alpha(j) / alpha_;
    return f < p_.F_min ? p_.F_min : (f > p_.F_max ? p_.F_max : f);
  }
  constexpr R rung_alpha(size_t j) const {
    if (hill_ || j < K) return alpha_;
    const R a = j == K ? alpha_ * R(0.5) : alpha_ * R(2);
    return a < auto_alpha_min<R> || a > auto_alpha_max<R> ? alpha_ : a;
  }
  // search = hill's steps in F: from sqrt 2 (the best F's error is flat within it) to 64 (from
  // a start three decades off, four switches).
  static constexpr R hill_step_min = R(1.4142135623730951);
  static constexpr R hill_step_max = R(64);
  static constexpr R hill_wide = R(16);    // the wide probe's lower lane: F / 16
  static constexpr size_t hill_raise = 2;  // rung_F(2): the lag guard's F x 8
  static constexpr size_t side(size_t j) { return j < K / 2 ? 0u : (j < K ? 1u : j); }

  AutoParams<R> p_;
  Status status_;
  Track live_{};
  Lane lanes_[lanes] = {};
  R rung_factor_[K] = {};
  Found found_[K + 2] = {};  // K + 2: adapt_alpha's two alpha rungs
  R score_ = R(0);           // the live filter's forgetting sum of SURE terms (without -s2)
  R weight_ = R(0);          // the weight score_ has gathered: 1 - (1 - g)^(scored samples)
  R F_ = R(0);
  R alpha_ = R(0);      // the live alpha (start.alpha unless adapt_alpha)
  uint32_t rungs_ = K;  // the candidates of a round: K, and 2 alpha rungs with adapt_alpha
  R gain_ = R(0);
  R obs_gain_ = R(0);  // the noise estimate's and the mask's: gain_, or 4 gain_ for hill
  R inv_window_ = R(0);
  R s2_ = R(0);
  R two_s2_ = R(0);
  R acc_e_ = R(0);  // forgetting sums of the clipped |e| and |r|; their means are acc / w_obs_
  R acc_r_ = R(0);
  R w_obs_ = R(0);
  R u1_ = R(0);
  R u2_ = R(0);
  uint32_t epoch_ = 1;
  uint32_t part_ = 1;
  uint32_t burn_ = 0;
  uint32_t tick_ = 0;
  uint32_t turn_ = 0;
  uint32_t ends_ = 0;
  uint32_t next_ = 0;
  uint32_t ladder_ = 0;  // wraps after 2^32 switches: harmless, a Found tag then only repeats
  uint32_t seen_ = 0;
  uint32_t have_ = 0;
  uint32_t masked_run_ = 0;
  R anchor_ = R(0);  // the mask's tracker of the kept samples: position and slope per scored sample
  R anchor_v_ = R(0);
  R anchor_ref_ = R(0);              // its prediction for the sample being scored
  bool suspect_ = false;             // the sample being scored may be an impulse: its terms wait
  Resolve resolve_ = Resolve::none;  // how the pending run ended on this sample
  Terms live_pend_{};                // the live filter's terms over the pending suspect samples
  uint32_t pend_n_ = 0;
  bool last_bad_ = false;
  bool live_ok_ =
      true;  // the live filter agreed with the anchor at the last scored sample  // the previous scored sample was flagged
  int8_t lag_sign_ = 0;  // the sign of the last scored residual beyond mean_r (0: within it)
  uint32_t lag_n_ = 0;   // scored samples in a row beyond mean_r with that sign
  uint32_t streak_ = 0;
  size_t streak_index_ = 0;
  uint32_t switches_ = 0;
  uint32_t rejected_ = 0;
  static constexpr size_t none = K + 2;  // no rung
  size_t switch_to_ = none;              // a rung to switch to on the next odd sample
  uint32_t scan_ = none;                 // the next rung to judge, none when not judging
  size_t scan_best_ = none;
  R scan_gain_ = R(0);
  bool odd_ = true;  // the last sample was odd: the first is even, scored
  // search = hill's state: the step in F of the two lanes, the way of the last switch (-1 down,
  // 1 up, 0 none yet), and the scored samples a lane needs before a judgement and after which
  // the step shortens.
  bool hill_ = false;
  uint32_t thrown_ = 0;           // scored samples the lag guard still ignores after an impulse
  bool run_off_tracker_ = false;  // the suspects' run holds a sample off the tracker
  uint32_t calm_wait_ = 0;        // scored samples until the lag CUSUM counts again
  // calm_wait_ after an impulse: epoch_, at least thrown_len (so thrown_ ends first). Kept, not
  // derived where it is used: computing it there cost the M4F 1.7 instructions a sample on
  // average on the hill, 2.8 on the ladder (GCC 12's code for observe()).
  uint32_t calm_len_ = thrown_len;
  int8_t drift_ = 0;  // the lag CUSUM (half units; > 0: residuals above)
  int8_t last_dir_ = 0;
  bool wide_ = false;         // at the finest step: the lower lane is the wide probe's
  uint32_t suspect_max_ = 8;  // scored samples a run of suspects may last: 32 for hill
  R step_ = R(4);
  uint32_t hill_min_ = 1;
  uint32_t hill_max_ = 1;
  // The objective derivative's state (step_derivative): the means of the last ref_taps blocks,
  // twice so that the FIR reads them in one run; the x2 of the live filter and the lanes at the
  // centres of the last hist_len blocks; the block being gathered; clean blocks in a row.
  static constexpr detail::DerivativeReference<R, ref_taps> ref_ =
      detail::derivative_reference<R, ref_gap, ref_taps>();
  R means_[2 * ref_taps] = {};
  R hist_[1 + lanes][hist_len] = {};
  R block_acc_ = R(0);
  R inv_block_ = R(1);
  R d_gain_ = R(0);    // the live score's forgetting per judgement: B samples' worth
  R mean_r_ = R(0);    // observe()'s mean residual, for the mask
  R last_mse_ = R(0);  // live_error() at the last judgement (a switch clears the score)
  uint32_t block_ = 1;
  uint32_t judged_per_ = 2;
  uint32_t block_n_ = 0;
  uint32_t means_pos_ = 0;
  uint32_t hist_pos_ = 0;
  uint32_t hist_ladder_ = 0xFFFFFFFFu;
  uint32_t clean_ = 0;
  uint32_t live_age_ = 0;
  uint32_t d_masked_run_ = 0;
  bool block_dirty_ = false;
  bool judge_pending_ = false;
};

}  // namespace qsmf
