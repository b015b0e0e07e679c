#pragma once
// FilterStage<V>: the filter-and-publish stage every channel kind holds (Channel<Codec> for
// qsmf's sensor frames, DbcChannel<V> for a DBC signal), written once: the qsmf filter in V
// (float, double or fixed point), its start at the first sample, a sample's step over the
// nominal T, a measured dt or several periods, refused and saturated steps turned into output
// status bits, the bits pending for the next output (lost, rejected frames), the output
// counters and the output's 4-bit alive counter (a DBC output uses more of its bits).
// FilterStage<V, Flt>: the filter is Flt, qsmf::Filter<V> unless a channel asks for
// qsmf::AutoFilter<V, K> (F = auto in the node), set up from StageSetup<Flt>::config. With a
// velocity ratio > 0 (a node channel's `velocity = stage`) the velocity it publishes is the
// velocity stage's (qsmf/velocity_stage.hpp): a constant-velocity Kalman filter on x1, stepped
// where qsmf steps, over the same dt; with a velocity gate > 0 as well (`velocity = gated`) the
// gated stage's (qsmf/gated_stage.hpp): the Kalman filter on the sample u, taking it where
// |u - x1| <= gate and coasting elsewhere. Float and double only (fixed point refuses both:
// bad_param).
#include <stddef.h>
#include <stdint.h>

#include "qsmf/auto_filter.hpp"
#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/detail/gated_kalman.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/scale.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"

namespace qsmf::hal {

struct ChannelCounters {
  DecodeCounters decode{};  // accepted, rejected by reason, lost
  uint32_t frames_out = 0;
  uint32_t filter_rejected = 0;  // samples the filter refused + holds (no echo as no sample)
  uint32_t saturated = 0;        // outputs with out_status::saturated
  uint32_t stale = 0;            // stale outputs
};

namespace detail {
// The filter's own params_type from the configuration's doubles.
template <class V> struct FilterSetup {  // float, double
  static constexpr Params<V> params(const Params<double>& p) {
    return {V(p.F), V(p.alpha), V(p.T)};
  }
};
template <class Int, int Frac> struct FilterSetup<Q<Int, Frac>> {
  static constexpr Params<double> params(const Params<double>& p) { return p; }
};

// T in a float filter's own type (a fixed-point filter steps over its nominal T only).
template <class V> struct StepReal_ { using type = V; };
template <class Int, int Frac> struct StepReal_<Q<Int, Frac>> { using type = double; };  // unused
template <class V> using StepReal = typename StepReal_<V>::type;

// The published velocity's Kalman filter: none (ratio 0: qsmf's own x2), the velocity stage's on
// x1 (gate 0), or the gated stage's on u (gate > 0). Both are qsmf::detail::GatedKalman, the
// gated stage's own, so that a channel steps the bits qsmf::VelocityStage and qsmf::GatedStage
// step: the stage's with KalmanCV's gains (computed in double) and its gate always open (for an
// x1 within KalmanCV's range its guard never acts: KalmanCV's range argument keeps |v| below
// 2^14 max_sample; beyond, up to qsmf's max/4, it clamps where KalmanCV alone could reach Inf),
// the gated stage's with GatedStage's gains (in V) and its gate.
template <class V> class StageKalman {
  enum class Kind : uint8_t { off, stage, gated };

 public:
  constexpr StageKalman(double ratio, double T, double gate = 0)
      : kind_(!(ratio > 0) ? Kind::off
              : gate != 0  ? Kind::gated
                           : Kind::stage),
        status_(check(kind_, ratio, T, gate)),
        gate_(V(gate)),
        k_(gains(kind_, status_, ratio, T), status_ == Status::ok ? V(ratio) : V(0),
           status_ == Status::ok ? V(T) : V(1)) {}
  constexpr Status status() const { return status_; }
  constexpr void reset(V x1) {
    if (kind_ != Kind::off)
      k_.reset(qsmf::detail::within(x1, KalmanCV<V>::max_sample) ? x1 : V(0), V(0));
  }
  // After a step qsmf took, over what it stepped: dt_us (its dt), else `periods` of T, else T
  // (FilterStage::step). The Kalman filter holds where the dt is outside its range. The gated
  // stage takes u where |u - x1| <= gate and u is within the Kalman filter's range (which
  // GatedStage refuses beyond), and coasts elsewhere. Returns whether the guard clamped it.
  // Inlined for its first test, which is all a channel without a stage pays (with the test out
  // of line the M4F's CAN node took 571.0 instructions per frame, inlined 561.1; 558.2 before
  // the gated stage).
  [[gnu::always_inline]] constexpr bool update(V u, V x1, uint32_t dt_us, uint32_t periods, V T) {
    return kind_ != Kind::off && step(u, x1, dt_us, periods, T);
  }
  constexpr V velocity(V x2) const { return kind_ != Kind::off ? k_.derivative() : x2; }
  constexpr uint32_t coasted() const { return k_.coasted(); }  // the gated stage's

 private:
  constexpr bool step(V u, V x1, uint32_t dt_us, uint32_t periods, V T) {
    const bool gated = kind_ == Kind::gated;
    const V z = gated ? u : x1;
    const bool take = !gated || (qsmf::detail::within(u, KalmanCV<V>::max_sample) &&
                                 qsmf::detail::abs(u - x1) <= gate_);
    const uint32_t sat = k_.saturated();
    if (dt_us == 0 && periods <= 1) {
      k_.step(z, take);
    } else {
      const V dt = dt_us != 0 ? V(dt_us) * V(1e-6) : V(periods) * T;
      if (dt == T)  // as VelocityStage::step(u, dt) and GatedStage::step(u, dt) do
        k_.step(z, take);
      else if (k_.period_ok(dt))
        k_.step(z, take, dt);
    }
    return k_.saturated() != sat;
  }
  static constexpr Status check(Kind kind, double ratio, double T, double gate) {
    if (kind == Kind::off) return Status::ok;
    const Status k = KalmanCV<V>::check(KalmanCVParams<V>::from_ratio(V(ratio), V(T)));
    if (k != Status::ok) return k;
    return kind == Kind::stage || V(gate) > V(0) ? Status::ok : Status::bad_param;
  }
  static constexpr AlphaBeta<V> gains(Kind kind, Status s, double ratio, double T) {
    if (s != Status::ok || kind == Kind::off) return {V(0), V(0)};
    if (kind == Kind::stage)
      return KalmanCV<V>(KalmanCVParams<V>::from_ratio(V(ratio), V(T))).gains();
    return qsmf::detail::kalata_gains(V(ratio) * V(T) * V(T));  // as GatedStage's
  }

  Kind kind_;
  Status status_;
  V gate_;
  qsmf::detail::GatedKalman<V> k_;
};
template <class Int, int Frac> class StageKalman<Q<Int, Frac>> {
 public:
  constexpr StageKalman(double ratio, double, double = 0) : refused_(ratio > 0) {}
  constexpr Status status() const { return refused_ ? Status::bad_param : Status::ok; }
  constexpr void reset(Q<Int, Frac>) {}
  constexpr bool update(Q<Int, Frac>, Q<Int, Frac>, uint32_t, uint32_t, double) { return false; }
  static constexpr uint32_t coasted() { return 0; }
  constexpr Q<Int, Frac> velocity(Q<Int, Frac> x2) const { return x2; }

 private:
  bool refused_;
};
}  // namespace detail

// What a channel's configuration gives the filter: qsmf's Params in double (every filter type's
// setup takes them), or an AutoFilter's AutoParams in double, converted once to its own type.
template <class Flt> struct StageSetup;
template <class V> struct StageSetup<qsmf::Filter<V>> {
  using config = Params<double>;
  static constexpr config default_config() { return {100.0, 2.0, 0.001}; }
  static constexpr auto params(const config& p) { return detail::FilterSetup<V>::params(p); }
  static constexpr double T(const config& p) { return p.T; }
};
template <class V, size_t K> struct StageSetup<qsmf::AutoFilter<V, K>> {
  using config = AutoParams<double>;
  static constexpr config default_config() { return {{100.0, 2.0, 0.001}, 1.0, 1e4}; }
  static constexpr AutoParams<V> params(const config& p) {
    AutoParams<V> a{{V(p.start.F), V(p.start.alpha), V(p.start.T)}, V(p.F_min), V(p.F_max)};
    a.ratio = V(p.ratio);
    a.memory_s = V(p.memory_s);
    a.margin = V(p.margin);
    a.objective = p.objective;
    a.adapt_alpha = p.adapt_alpha;
    a.search = p.search;
    return a;
  }
  static constexpr double T(const config& p) { return p.start.T; }
};

template <class V, class Flt = qsmf::Filter<V>> class FilterStage {
 public:
  using filter_type = Flt;
  using setup = StageSetup<Flt>;

  constexpr FilterStage(const typename setup::config& p, bool start_at_first_sample,
                        double velocity_ratio = 0, double velocity_gate = 0)
      : filter_(setup::params(p)),
        kalman_(velocity_ratio, setup::T(p), velocity_gate),
        T_(detail::StepReal<V>(setup::T(p))),
        status_(filter_type::check(setup::params(p)) != Status::ok
                    ? filter_type::check(setup::params(p))
                    : kalman_.status()),
        start_at_first_sample_(start_at_first_sample) {}

  constexpr Status status() const { return status_; }

  // What the next output reports of frames that published nothing (out_status::lost, rejected).
  constexpr void mark(uint8_t bits) { pending_ = uint8_t(pending_ | bits); }

  // One sample: the filter starts at it (first sample, if so configured) or steps over the
  // nominal T (dt_us = 0, periods <= 1), the measured dt_us, or `periods` nominal periods. Returns
  // the output's status bits for it: out_status::rejected exactly when the filter refused it
  // (counted), saturated when its state saturated.
  // Always inlined: each channel then folds it into its own on_frame() as before the stage was
  // shared (out of line, shared by two channels, it cost the M4F 23 instructions per frame).
  [[gnu::always_inline]] uint8_t take(V u, uint32_t dt_us, uint32_t periods) {
    uint8_t flags = 0;
    if (!started_ && start_at_first_sample_) {
      filter_.reset(u);
      kalman_.reset(filter_.value());
    } else {
      const uint32_t rej0 = filter_.rejected();
      const uint32_t sat0 = filter_.saturated();
      step(u, dt_us, periods);
      if (filter_.rejected() != rej0) {
        flags |= out_status::rejected;
        qsmf::detail::sat_inc(filter_rejected_);
      } else if (kalman_.update(u, filter_.value(), dt_us, periods, T_)) {
        flags |= out_status::saturated;  // the gated stage's guard clamped its velocity
      }
      if (filter_.saturated() != sat0) flags |= out_status::saturated;
    }
    started_ = true;
    return flags;
  }

  // A frame with no sample to take (an ultrasonic no-echo held, no time passed): the output
  // holds, marked rejected, and counts as a refused sample.
  uint8_t hold() {
    qsmf::detail::sat_inc(filter_rejected_);
    return out_status::rejected;
  }

  // The velocity the output publishes: qsmf's x2, or the velocity stage's or gated stage's.
  constexpr V velocity() const { return kalman_.velocity(filter_.derivative()); }
  // Samples the gated stage's Kalman filter coasted through (outside the gate; 0 otherwise).
  constexpr uint32_t coasted() const { return kalman_.coasted(); }

  // An output frame's status: its own bits and the pending ones, which it now reports.
  uint8_t output_status(uint8_t flags) {
    const uint8_t s = uint8_t(flags | pending_);
    pending_ = 0;
    return s;
  }
  // Counts a published output frame and advances the alive counter.
  void published(bool saturated) {
    if (saturated) qsmf::detail::sat_inc(saturated_);
    qsmf::detail::sat_inc(frames_out_);
    ++alive_;
  }
  void count_stale() { qsmf::detail::sat_inc(stale_); }

  // qsmf's output frame (PROTOCOL.md): value and derivative through the scales, int24, the
  // status bits (saturated also when a value did not fit), the 4-bit alive counter.
  [[gnu::always_inline]] CanFrame publish_qsmf(FrameId id, const Scale<V>& value_out,
                                               const Scale<V>& derivative_out, uint8_t flags) {
    bool sat = false;
    OutputMsg m;
    m.value = value_out.to_int(filter_.value(), i24_min, i24_max, sat);
    m.derivative = derivative_out.to_int(velocity(), i24_min, i24_max, sat);
    m.status = output_status(uint8_t(flags | (sat ? out_status::saturated : 0)));
    m.alive = uint8_t(alive_ & 0x0Fu);
    published((m.status & out_status::saturated) != 0);
    return encode(id, m);
  }

  constexpr uint32_t alive() const { return alive_; }
  constexpr const filter_type& filter() const { return filter_; }
  // The stage's counts (the decoder's are the channel's to add).
  constexpr ChannelCounters counters() const {
    ChannelCounters c;
    c.frames_out = frames_out_;
    c.filter_rejected = filter_rejected_;
    c.saturated = saturated_;
    c.stale = stale_;
    return c;
  }

 private:
  void step(V u, uint32_t dt_us, uint32_t periods) {
    if constexpr (is_q<V>) {
      filter_.step(u);  // fixed point: nominal T only (the channel's setup refused timestamps)
    } else {
      if (dt_us != 0)
        filter_.step(u, V(dt_us) * V(1e-6));
      else if (periods > 1)
        filter_.step(u, V(periods) * T_);
      else
        filter_.step(u);
    }
  }

  filter_type filter_;
  detail::StageKalman<V> kalman_;  // velocity = stage (on x1) or gated (on u): its Kalman filter
  // Converted once, so a lost frame costs no double->float helper.
  detail::StepReal<V> T_;
  Status status_;
  bool start_at_first_sample_;
  bool started_ = false;
  uint8_t pending_ = 0;
  uint32_t alive_ = 0;
  uint32_t frames_out_ = 0;
  uint32_t filter_rejected_ = 0;  // samples the filter refused + holds
  uint32_t saturated_ = 0;        // outputs with out_status::saturated
  uint32_t stale_ = 0;            // stale outputs
};

}  // namespace qsmf::hal
