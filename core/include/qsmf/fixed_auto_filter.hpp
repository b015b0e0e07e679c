#pragma once
// qsmf::FixedAutoFilter<Qt, K>: AutoFilter (auto_filter.hpp) in integer arithmetic, for the
// fixed-point samples of FixedFilter (fixed_filter.hpp): the same live filter, the same K-rung
// ladder judged in evaluation windows by two candidate filters at a time, the same SURE score,
// noise estimate, impulse anchor (suspects scored against it once their run comes back), lag
// guard and switching rule, the same even/odd split of scoring and bookkeeping. Every
// filter is a FixedFilter step (bit for bit qsmf::step on FixedCoeffs), so the live output is
// what a FixedFilter at the live F gives.
//
// What differs from the float AutoFilter, and why:
// - The ladder lives on a grid of F fixed at setup: levels start.F x sqrt(ratio)^i within
//   [F_min, F_max] (at most G of them), each level's c, alpha c and |d| clamp computed once from
//   Params<double> by FixedCoeffs (construct the filter constexpr in firmware, as FixedCoeffs: no
//   double arithmetic then reaches the image). Rung j of the ladder around live level L is level
//   L + 2j - (K-1), clamped to the grid: the float ladder's F x ratio^(j - (K-1)/2), with its
//   ends at the grid's ends instead of at F_min and F_max exactly.
// - Forgetting means use gains 2^-g (shifts): g = round(log2(memory_s / 2T)), so the memory is
//   memory_s rounded to a power of two periods. Instead of being normalised by a gathered weight
//   (a division per sample) a mean starts with the gain 1/(n + 1) of the running average, rounded
//   down to a power of two, until that reaches 2^-g (Ramp): without it the first value, one
//   noisy term, weighed on the live error for a whole memory and K = 8 switched 10 to 14 times
//   in test_fixed_auto_filter.cpp where the double one switched 2 to 8 times.
// - A window's mean is its sum over the nominal number of scored samples, 3/2 a power of two (a
//   shift and a multiply by 2/3 in Q0.16): a masked sample counts as a difference of 0, which draws the mean towards 0 (fewer
//   switches, never more).
// - A step whose result lies exactly on a bound of (21b)'s clamp counts as clamped (D = 0).
// - A run of suspects that ends enters the live error as one update of its mean (a reciprocal
//   of the count, n <= 8), with the ramp's shift less floor(log2 n): the float one's gain times
//   n, rounded down to a power of two.
//
// Scaling and overflow of the scores (R = raw units of the sample, 2^-Frac):
//   e   = x1 - u at the sample's scale (x1 rounded from scale S), |e| clipped at 2^22 R: a filter
//         that far off is judged as that far off, which is still far worse than any filter
//         near the signal (64 units for q16_16; a recording whose errors reach that needs a
//         format with fewer fraction bits);  e^2 < 2^44 R^2
//   D   = dx1/du = c / (c + |v'|) in [0, 1] as a Q0.16 (D16 <= 2^16), by one 32-bit division:
//         c + |v'| < 2^32 (c < 2^30, |v'| < 2^31) is shifted right until it is below 2^16, c
//         (which is smaller) with it, so (c' << 16) < 2^32; the relative error is below 2^-15
//   s2  = (pi / 12) mean|u(k) - 2u(k-1) + u(k-2)|^2 in R^2, from a mean held with 16 extra
//         fraction bits (the means of |e2| and of the prediction residual |r| are clipped at
//         2^22 R, so they stay below 2^38 there); s2 < 2^43, 2 s2 D16 < 2^60
//   t   = e^2 + (2 s2 D16 >> 16) < 2^45 R^2, the SURE term less its constant -s2
//   the live error's mean: with 16 extra fraction bits, < 2^61
//   a window's sum of t(lane) - t(live): at most 2^16 scored samples (check() keeps
//         memory_s / T <= 2^20, a window is memory_s / 8 and 3/8 of it is scored), < 2^61
// No product or sum can leave int64; nothing divides by 0 (c >= 16 LSB, checked by FixedCoeffs).
#include <stddef.h>
#include <stdint.h>

#include "qsmf/auto_filter.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"

namespace qsmf {

template <class Qt, size_t K, size_t G = 24, int Guard = default_guard(Qt::frac_bits)>
class FixedAutoFilter {
  static_assert(is_q<Qt>, "qsmf::FixedAutoFilter<Qt, K>: Qt must be a qsmf::Q<Int, Frac>");
  static_assert(K >= 2 && K <= 32, "qsmf::FixedAutoFilter<Qt, K>: K candidates, 2 to 32");
  static_assert(G >= 2 && G <= 64, "qsmf::FixedAutoFilter: G grid levels, 2 to 64");

 public:
  using params_type = AutoParams<double>;
  using coeffs_type = FixedCoeffs<Qt, Guard>;
  static constexpr size_t lanes = 2;
  static constexpr size_t grid_size = G;

  // Params that check() refuses give an inert filter (status.hpp): it stays at 0.
  constexpr explicit FixedAutoFilter(const AutoParams<double>& p) : base_(p.start) {
    status_ = setup(p);
    if (status_ != Status::ok) {
      base_ = coeffs_type{Params<double>{0.0, 0.0, 0.0}};  // every coefficient 0
      live_ = Track{};
      return;
    }
    for (size_t i = 0; i < lanes; ++i) start_window(lanes_[i]);
  }

  // AutoParams' check (auto_filter.hpp), then what this format holds: every level of the grid a
  // FixedCoeffs accepts, at most G levels, memory_s / T <= 2^20 (see "Scaling and overflow").
  static constexpr Status check(const AutoParams<double>& p) {
    FixedAutoFilter f{p};
    return f.status();
  }
  constexpr Status status() const { return status_; }

  constexpr Qt step(Qt u) {
    if (status_ != Status::ok) return Qt::from_raw(0);
    odd_ = !odd_;
    const bool scored = !odd_ && observe(u.raw);
    u2_ = u1_;
    u1_ = u.raw;
    if (have_ < 2u) ++have_;
    if (seen_ < epoch_) ++seen_;
    const Terms t_live = stepscored(live_, u, scored);
    if (scored) {
      if (resolve_ != Resolve::none) commit_live();
      if (suspect_) {
        live_pend_.sure += t_live.sure;
        live_pend_.masked += t_live.masked;
        ++pend_n_;
      } else {
        score16_ += (t_live.sure * 65536 - score16_) >> score_ramp_.take(g_);
      }
    }
    for (size_t i = 0; i < lanes; ++i) {
      Lane& l = lanes_[i];
      const bool judged = scored && l.age > burn_;
      ++l.age;
      const Terms t = stepscored(l.t, u, judged);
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
    return value();
  }

  constexpr Qt value() const {
    return Qt::from_raw(typename Qt::raw_type(detail::round_shr(live_.s.x1, Guard)));
  }
  // x2 = v / T, as FixedFilter::derivative().
  constexpr Qt derivative() const {
    const int64_t x2 =
        detail::round_shr(int64_t(live_.s.v) * int64_t(base_.inv_T), Guard + base_.inv_T_shift);
    return Qt::from_raw(typename Qt::raw_type(detail::sat(x2, Qt::raw_min, Qt::raw_max)));
  }
  static constexpr uint32_t rejected() { return 0; }  // every raw value is a valid sample
  constexpr uint32_t saturated() const { return live_.s.saturated; }
  constexpr uint32_t switches() const { return switches_; }
  // The live F's grid level (0 = the lowest) and the levels in all.
  constexpr uint32_t live_level() const { return level_; }
  constexpr uint32_t levels() const { return levels_; }
  // The live tuning as its coefficients hold it (F from c = round(F T^2 2^S), within 1/(2c) of
  // the level's F; alpha from alpha c), in double: for the host's reports; it does double
  // arithmetic, so firmware reads live_level() and live_c() instead.
  constexpr Params<double> params() const {
    if (status_ != Status::ok) return Params<double>{0.0, 0.0, 0.0};
    const double T = double(base_.T_raw) / double(int64_t(1) << base_.T_shift);
    const double c = double(live_.k.c) / double(int64_t(1) << coeffs_type::scale);
    return Params<double>{c / (T * T), double(live_.k.ac) / double(live_.k.c), T};
  }
  // The live filter's c = F T^2 at scale S (its coefficients are those of FixedCoeffs at its F).
  constexpr int32_t live_c() const { return live_.k.c; }
  // The running estimates, in raw units squared: the noise variance and the live error.
  constexpr int64_t noise_variance_raw() const { return s2_; }
  constexpr int64_t live_error_raw() const { return (score16_ >> 16) - s2_; }

  // As FixedFilter::reset: every filter takes (x1, x2); the tuning and the scores stay.
  constexpr void reset(Qt x1, Qt x2) {
    if (status_ != Status::ok) return;
    live_.s.x1 = detail::shift_left(x1.raw, Guard);
    const int64_t v =
        detail::round_shr(int64_t(x2.raw) * int64_t(base_.T_raw), base_.T_shift - Guard);
    live_.s.v = int32_t(detail::sat(v, -0x7FFFFFFF, 0x7FFFFFFF));
    for (size_t i = 0; i < lanes; ++i) take_live_state(lanes_[i].t);
    have_ = 0;
  }
  constexpr void reset(Qt u0) { reset(u0, Qt::from_raw(0)); }

 private:
  static constexpr int64_t e_max = int64_t(1) << 22;

  struct Level {  // what differs between the grid's FixedCoeffs
    int32_t c = 0;
    int32_t ac = 0;
    uint64_t dmax = 0;
  };
  struct Track {
    coeffs_type k{Params<double>{0.0, 0.0, 0.0}};
    FixedState s{};
  };
  // A scored sample's terms as a reading (SURE) and as an impulse (the second for a suspect
  // only), as AutoFilter's; the sums of a run of suspects, less the live filter's for a lane.
  struct Terms {
    int64_t sure = 0;
    int64_t masked = 0;
  };
  enum class Resolve : uint8_t { none, impulse, readings };
  struct Lane {
    Track t{};
    Terms pend{};
    uint32_t pend_n = 0;
    int64_t diff = 0;
    uint32_t scored = 0;
    uint32_t age = 0;
    uint32_t rung = 0;
    uint32_t ladder = 0;
  };
  // The shifts of a running average that becomes a forgetting one: 2^-shift for the n-th value
  // (n from 0) is 1/(n + 1) rounded down to a power of two, until shift reaches its most.
  struct Ramp {
    uint32_t n = 0;
    uint32_t shift = 0;
    constexpr uint32_t take(uint32_t most) {
      const uint32_t s = shift;
      if (shift < most) {
        ++n;
        if (n + 1u >= (uint32_t(2) << shift)) ++shift;
      }
      return s;
    }
  };
  struct Found {
    int64_t mean = 0;  // R^2 per scored sample: the rung's error less the live one's
    uint32_t ladder = 0xFFFFFFFFu;
    uint8_t n = 0;  // windows averaged, up to the 8 of the forgetting mean
    uint8_t shift = 0;
  };

  static constexpr int64_t clip(int64_t x) {
    const int64_t a = x < 0 ? -x : x;
    return a < e_max ? a : e_max;
  }

  constexpr Status setup(const AutoParams<double>& p) {
    const Status s = qsmf::check(p);
    if (s != Status::ok) return s;
    // Its grid holds one alpha's coefficients: alpha is not chosen here (the float one chooses).
    if (p.adapt_alpha) return Status::bad_param;
    // The objective derivative is the float AutoFilter's only (auto_filter.hpp): refused here;
    // so is the hill search: this one runs the ladder (AutoSearch::automatic picks it here).
    if (p.objective != AutoObjective::value) return Status::bad_param;
    if (p.search == AutoSearch::hill) return Status::bad_param;
    if (base_.status() != Status::ok) return base_.status();
    if (!(p.memory_s / p.start.T <= double(1 << 20))) return Status::bad_param;
    const double rise = detail::sqrt(p.ratio);
    // The grid: start.F's level and every sqrt(ratio) rise up and down within [F_min, F_max].
    uint32_t below = 0, above = 0;
    for (double f = p.start.F / rise; f >= p.F_min; f = f / rise) ++below;
    for (double f = p.start.F * rise; f <= p.F_max; f = f * rise) ++above;
    if (below + above + 1u > G) return Status::bad_range;
    levels_ = below + above + 1u;
    start_level_ = below;
    double f = p.start.F;
    for (uint32_t i = 0; i < below; ++i) f = f / rise;
    for (uint32_t i = 0; i < levels_; ++i) {
      const coeffs_type k{Params<double>{f, p.start.alpha, p.start.T}};
      if (k.status() != Status::ok) return k.status();
      grid_[i] = Level{k.c, k.ac, k.dmax};
      f = f * rise;
    }
    level_ = start_level_;
    live_.k = coeffs_of(level_);
    const double n = p.memory_s / (2.0 * p.start.T);  // scored samples in the memory
    g_ = 0;
    while (g_ < 30 && double(uint64_t(1) << (g_ + 1)) <= n * 1.4142135623730951) ++g_;
    margin16_ = int64_t(p.margin * 65536.0 + 0.5);
    epoch_ = uint32_t(p.memory_s / p.start.T / 4.0);
    // part_ odd samples between window ends, a power of two near epoch / 8 (the float one's
    // epoch / (4 lanes), the nearest): a window is 4 part_ samples, a quarter burn-in, 3 part_ / 2 scored.
    part_log2_ = 0;
    while (part_log2_ < 20u && double(uint32_t(2) << part_log2_) <=
                                   double(epoch_) / double(4 * lanes) * 1.4142135623730951)
      ++part_log2_;
    part_ = uint32_t(1) << part_log2_;
    burn_ = part_;
    return Status::ok;
  }

  // Level i's coefficients: the start's (1/T, T and their shifts), with level i's c, alpha c,
  // c^2, 2c and |d| clamp (what FixedCoeffs computes for that F).
  constexpr coeffs_type coeffs_of(uint32_t i) const {
    coeffs_type k = base_;
    const Level& l = grid_[i];
    k.c = l.c;
    k.ac = l.ac;
    k.c2 = detail::mul_wide(uint32_t(l.c), uint32_t(l.c));
    k.two_c = 2u * uint64_t(uint32_t(l.c));
    k.dmax = l.dmax;
    return k;
  }

  constexpr uint32_t rung_level(uint32_t j) const {
    const int32_t at = int32_t(level_) + 2 * int32_t(j) - int32_t(K - 1);
    return at < 0 ? 0u : (at >= int32_t(levels_) ? levels_ - 1u : uint32_t(at));
  }

  // One FixedFilter step; when `score`, its SURE term t (see the top).
  constexpr Terms stepscored(Track& f, Qt u, bool score) const {
    const int32_t v = f.s.v;
    const int64_t d = f.s.x1 - detail::shift_left(u.raw, Guard);
    qsmf::step(f.k, f.s, u);
    if (!score) return Terms{};
    const int64_t vn = f.s.v, c = f.k.c, ac = f.k.ac;
    // Linear iff v' lies strictly inside the clamp the step applied (fixed_filter.hpp: for
    // d > 0 and v > c the lower bound always acts, and the mirror).
    const bool linear =
        d > 0 ? (v <= c && vn > v - c && vn < v + ac) : (v >= -c && vn > v - ac && vn < v + c);
    int64_t D16 = 0;
    if (linear) {
      const uint32_t den = uint32_t(c) + uint32_t(vn < 0 ? -vn : vn);
      const int sh = den >= 0x10000u ? 16 - __builtin_clz(den) : 0;
      D16 = int64_t(((uint32_t(c) >> sh) << 16) / (den >> sh));
    }
    const int64_t x1 = detail::round_shr(f.s.x1, Guard);
    const int64_t e = clip(x1 - int64_t(u.raw));
    Terms t{e * e + ((2 * s2_ * D16) >> 16), 0};
    if (suspect_) {
      const int64_t a = clip(x1 - ref_);  // against the anchor, as AutoFilter's
      t.masked = a * a + s2_;
    }
    return t;
  }

  // A run of suspects has ended: the live error takes their terms as AutoFilter's does, one
  // update of their mean with the gain times their number (a shift less by log2 of it, rounded
  // down). The mean by a reciprocal: n <= 8 sums of terms < 2^45 are < 2^48; >> 8 and times
  // 2^16 / n stays below 2^56.
  constexpr void commit_live() {
    if (pend_n_ > 0u) {
      const int64_t sum = resolve_ == Resolve::impulse ? live_pend_.masked : live_pend_.sure;
      const int64_t m = ((sum >> 8) * int64_t(65536u / pend_n_)) >> 8;
      uint32_t sh = score_ramp_.take(g_);
      for (uint32_t n = pend_n_; n > 1u && sh > 0u; n >>= 1) --sh;
      score16_ += (m * 65536 - score16_) >> sh;
    }
    live_pend_ = Terms{};
    pend_n_ = 0;
  }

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

  // The noise estimate, the mask and the lag guard, as AutoFilter's (auto_filter.hpp), on raw
  // samples. The anchor in raw units with 16 fraction bits (as the means): position and slope
  // per scored sample, |value| < 2^47 (samples are 32-bit); its gains 1/2 and 1/8 are shifts.
  constexpr bool observe(int32_t u) {
    suspect_ = false;
    resolve_ = Resolve::none;
    const int64_t u16 = int64_t(u) * 65536;
    if (have_ < 2) {
      anchor16_ = u16;
      anchor_v16_ = 0;
      drop_pending();
      return false;
    }
    const int64_t pred = detail::round_shr(live_.s.x1 + live_.s.v, Guard);
    const int64_t pred16 = pred * 65536;
    const int64_t pt16 = anchor16_ + anchor_v16_;
    const int64_t e16 = clip(int64_t(u) - 2 * int64_t(u1_) + int64_t(u2_)) * 65536;
    const uint32_t sh = obs_ramp_.take(g_);
    const bool first = sh == 0;
    const bool judge = !first && r16_ > 0;
    const int64_t limit = 5 * r16_;
    const int64_t odd_off = int64_t(u1_) * 65536 - (anchor16_ + anchor_v16_ / 2);
    const bool odd_bad = judge && (odd_off < 0 ? -odd_off : odd_off) > limit;
    const int64_t gap = pred16 - pt16;
    const bool live_ok = !last_bad_ && !odd_bad && (gap < 0 ? -gap : gap) <= limit;
    live_ok_ = live_ok;
    const int64_t pa16 = live_ok ? pred16 : pt16;
    const int64_t r16 = clip(detail::round_shr(u16 - pa16, 16)) * 65536;
    const uint32_t run = masked_run_;
    const bool masked = judge && r16 > limit && run < 8u;
    // (A mean of 0, a quantised input at rest, clips and masks nothing: it could never grow.)
    if (!masked && !odd_bad && !last_bad_)
      e16_ += ((e16 < 3 * e16_ || first || e16_ == 0 ? e16 : 3 * e16_) - e16_) >> sh;
    last_bad_ = masked;
    const int64_t a = e16_ >> 8;            // mean |e2| with 8 fraction bits, < 2^30
    s2_ = (((a * a) >> 16) * 17157) >> 16;  // 17157 = pi / 12 in Q0.16
    r16_ += ((r16 < 3 * r16_ || first || r16_ == 0 ? r16 : 3 * r16_) - r16_) >> sh;
    if (masked) {
      anchor16_ = pa16;
      ++masked_run_;
    } else if (run >= 8u) {
      resolve_ = Resolve::readings;
      anchor16_ = u16;
      anchor_v16_ = 0;
      masked_run_ = 0;
    } else {
      anchor16_ = pa16 + (u16 - pa16) / 2;
      anchor_v16_ += (u16 - pt16) / 8;  // its own slope, as AutoFilter's
      masked_run_ = 0;
    }
    if (!masked && resolve_ == Resolve::none && run > 0u) resolve_ = Resolve::impulse;
    ref_ = detail::round_shr(pa16, 16);
    // The lag guard: 16 scored residuals in a row beyond mean |r| and of one sign.
    const int64_t d16 = u16 - pred16;
    const int8_t sign = r16_ <= 0     ? int8_t(0)
                        : d16 > r16_  ? int8_t(1)
                        : d16 < -r16_ ? int8_t(-1)
                                      : int8_t(0);
    lag_n_ = sign == 0 || sign != lag_sign_ ? 0u : lag_n_ + 1u;
    lag_sign_ = sign;
    if (lag_n_ >= 16u && seen_ >= epoch_ && switch_to_ == K && level_ + 1u < levels_) {
      switch_to_ = K / 2 + 1;
      lag_n_ = 0;
    }
    suspect_ = masked;
    return seen_ >= epoch_;
  }

  constexpr void schedule() {
    ++tick_;
    const bool ends = tick_ >= part_;
    if (!ends || part_ < 3u) {
      if (switch_to_ < K) {
        switch_to(switch_to_);
        switch_to_ = K;
      } else if (scan_ < K) {
        scan_one();
      }
    }
    if (!ends) return;
    tick_ = 0;
    Lane& l = lanes_[turn_];
    turn_ = turn_ + 1u == lanes ? 0u : turn_ + 1u;
    end_window(l);
    start_window(l);
    if (++ends_ >= K) {
      ends_ = 0;
      scan_ = 0;
      scan_best_ = K;
    }
  }

  constexpr void end_window(const Lane& l) {
    if (l.ladder != ladder_ || l.scored == 0) return;
    // diff / (3 part_ / 2): |diff >> part_log2_| < 2^46 (1.5 times a term), times 43691 < 2^62.
    const int64_t m = ((l.diff >> part_log2_) * 43691) >> 16;
    Found& f = found_[l.rung];
    if (f.ladder != ladder_) f = Found{0, ladder_, 0, 0};
    f.mean += (m - f.mean) >> f.shift;  // a running average, then about 8 windows, as AutoFilter
    if (f.shift < 3u && ++f.n + 1u >= (2u << f.shift)) ++f.shift;
  }

  constexpr void start_window(Lane& l) {
    l.rung = next_;
    next_ = next_ + 1u == K ? 0u : next_ + 1u;
    l.t.k = coeffs_of(rung_level(l.rung));
    l.t.s.saturated = 0;
    if (live_ok_) {
      take_live_state(l.t);
    } else {  // from the anchor, as AutoFilter's (x1 at Guard's scale, v per sample)
      l.t.s.x1 = detail::round_shr(anchor16_ + anchor_v16_ / 2, 16 - Guard);
      l.t.s.v = int32_t(
          detail::sat(detail::round_shr(anchor_v16_ / 2, 16 - Guard), -0x7FFFFFFF, 0x7FFFFFFF));
    }
    l.diff = 0;
    l.scored = 0;
    l.age = 0;
    l.pend = Terms{};
    l.pend_n = 0;
    l.ladder = ladder_;
  }

  constexpr void scan_one() {
    const Found& f = found_[scan_];
    if (f.ladder == ladder_ && (scan_best_ == K || f.mean < scan_gain_)) {
      scan_best_ = scan_;
      scan_gain_ = f.mean;
    }
    if (++scan_ == K) decide(scan_best_, scan_gain_);
  }

  constexpr void decide(size_t best, int64_t best_gain) {
    const int64_t live_mse = score_ramp_.n == 0 ? 0 : live_error_raw();
    const bool wins = best < K && live_mse > 0 && best_gain < -((live_mse * margin16_) >> 16) &&
                      rung_level(uint32_t(best)) != level_;
    if (!wins) {
      streak_ = 0;
      return;
    }
    const bool below = best < K / 2;  // two rounds on one side: the nearer, as AutoFilter
    if (streak_ == 0 || below != (streak_index_ < K / 2)) {
      streak_ = 1;
      streak_index_ = best;
      return;
    }
    streak_ = 0;
    switch_to_ = below ? (best > streak_index_ ? best : streak_index_)
                       : (best < streak_index_ ? best : streak_index_);
  }

  constexpr void switch_to(size_t best) {
    level_ = rung_level(uint32_t(best));
    const FixedState s = live_.s;
    live_.k = coeffs_of(level_);
    live_.s = s;
    score_ramp_ = Ramp{};  // the live error is gathered again, for the new F
    score16_ = 0;
    detail::sat_inc(switches_);
    drop_pending();
    ++ladder_;
    next_ = 0;
  }

  coeffs_type base_;  // the start's coefficients: 1/T and T for every level
  Status status_ = Status::ok;
  Track live_{};
  Lane lanes_[lanes] = {};
  Level grid_[G] = {};
  Found found_[K] = {};
  int64_t score16_ = 0;  // the live error's forgetting mean of t, 16 fraction bits
  int64_t s2_ = 0;
  int64_t e16_ = 0;  // forgetting means of the clipped |e2| and |r|, 16 fraction bits
  int64_t r16_ = 0;
  int64_t margin16_ = 0;
  int64_t scan_gain_ = 0;
  int32_t u1_ = 0, u2_ = 0;
  uint32_t levels_ = 1, start_level_ = 0, level_ = 0;
  uint32_t g_ = 0;
  uint32_t epoch_ = 1, part_ = 1, part_log2_ = 0, burn_ = 0;
  uint32_t tick_ = 0, turn_ = 0, ends_ = 0, next_ = 0, ladder_ = 0;
  uint32_t seen_ = 0, have_ = 0, masked_run_ = 0, streak_ = 0;
  size_t streak_index_ = 0;
  uint32_t scan_ = K;
  size_t scan_best_ = K;
  size_t switch_to_ = K;
  uint32_t switches_ = 0;
  Ramp score_ramp_{};
  Ramp obs_ramp_{};
  int64_t anchor16_ = 0, anchor_v16_ = 0;  // the mask's anchor (observe())
  int64_t ref_ = 0;                        // its prediction for the sample scored, raw
  Terms live_pend_{};
  uint32_t pend_n_ = 0;
  uint32_t lag_n_ = 0;
  int8_t lag_sign_ = 0;
  Resolve resolve_ = Resolve::none;
  bool suspect_ = false, last_bad_ = false, live_ok_ = true;
  bool odd_ = true;
};

}  // namespace qsmf
