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
// where qsmf steps, over the same dt; float and double only (fixed point refuses it: bad_param).
#include <stddef.h>
#include <stdint.h>

#include "qsmf/auto_filter.hpp"
#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/detail/fixed_math.hpp"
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

// The velocity stage's Kalman filter on x1 (ratio > 0), or none (ratio 0: qsmf's own x2).
template <class V> class StageKalman {
 public:
  constexpr StageKalman(double ratio, double T)
      : on_(ratio > 0),
        k_(KalmanCVParams<V>::from_ratio(on_ ? V(ratio) : V(0), on_ ? V(T) : V(1))) {}
  constexpr Status status() const { return on_ ? k_.status() : Status::ok; }
  constexpr void reset(V x1) {
    if (on_) k_.reset(x1);
  }
  // After a step qsmf took, over what it stepped: dt_us (its dt), else `periods` of T, else T
  // (FilterStage::step). The Kalman filter holds where the dt is outside its range.
  constexpr void update(V x1, uint32_t dt_us, uint32_t periods, V T) {
    if (!on_) return;
    if (dt_us == 0 && periods <= 1) {
      k_.update(x1);
      return;
    }
    const V dt = dt_us != 0 ? V(dt_us) * V(1e-6) : V(periods) * T;
    if (dt == T)  // as VelocityStage::step(u, dt) does
      k_.update(x1);
    else if (k_.period_ok(dt))
      k_.update(x1, dt);
  }
  constexpr V velocity(V x2) const { return on_ ? k_.derivative() : x2; }

 private:
  bool on_;
  KalmanCV<V> k_;
};
template <class Int, int Frac> class StageKalman<Q<Int, Frac>> {
 public:
  constexpr StageKalman(double ratio, double) : refused_(ratio > 0) {}
  constexpr Status status() const { return refused_ ? Status::bad_param : Status::ok; }
  constexpr void reset(Q<Int, Frac>) {}
  constexpr void update(Q<Int, Frac>, uint32_t, uint32_t, double) {}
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
    return a;
  }
  static constexpr double T(const config& p) { return p.start.T; }
};

template <class V, class Flt = qsmf::Filter<V>> class FilterStage {
 public:
  using filter_type = Flt;
  using setup = StageSetup<Flt>;

  constexpr FilterStage(const typename setup::config& p, bool start_at_first_sample,
                        double velocity_ratio = 0)
      : filter_(setup::params(p)),
        kalman_(velocity_ratio, setup::T(p)),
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
      } else {
        kalman_.update(filter_.value(), dt_us, periods, T_);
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

  // The velocity the output publishes: qsmf's x2, or the velocity stage's.
  constexpr V velocity() const { return kalman_.velocity(filter_.derivative()); }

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
  detail::StageKalman<V> kalman_;  // velocity = stage: the Kalman filter on x1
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
