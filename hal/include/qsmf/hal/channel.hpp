#pragma once
// Channel<Codec>: one sensor channel end to end, allocation-free, for the Linux node and for
// firmware alike: decoder (never trusts a frame) -> codec (counts or echo time -> sample) ->
// qsmf filter (float, double or fixed point, chosen by the codec's V) -> output frame.
//
//   using Ch = qsmf::hal::Channel<qsmf::hal::EncoderCodec<float>>;
//   Ch::Config cfg;  cfg.params = {2000.0, 4.0, 0.001};  cfg.codec.counts_per_rev = 4096;
//   Ch ch{cfg};  if (!ch.ok()) { puts(ch.setup_error()); }
//   qsmf::hal::CanFrame out;
//   if (ch.on_frame(in, out).published) send(out);
//
// One output frame is published per frame that produced a sample or a "hold"; rejected frames
// publish nothing but set out_status::rejected on the next output; alive-counter gaps set
// out_status::lost. stale() publishes the held state with out_status::stale: the caller (the node
// or the firmware's timer) decides when an input is stale. The caller routes frames by
// input_id(); a frame on another identifier is counted as wrong_id and changes nothing else.
#include <stdint.h>

#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/codec_status.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/encoder_codec.hpp"
#include "qsmf/hal/filter_stage.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/sample.hpp"
#include "qsmf/hal/scale.hpp"
#include "qsmf/hal/ultrasonic_codec.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"

namespace qsmf::hal {

// What happened to one input frame.
struct ChannelEvent {
  Reject reject = Reject::none;        // why the decoder refused it (none: accepted)
  uint32_t lost = 0;                   // frames lost just before it
  SampleKind kind = SampleKind::none;  // what the codec made of an accepted frame
  bool filter_rejected = false;        // the filter refused the sample (or held for no sample)
  bool published = false;              // out holds a frame to send
};

// Runtime-polymorphic view, so a node can hold channels of different codecs and policies in one
// array. The destructor is protected and non-virtual: channels are never deleted through it.
class ChannelInterface {
 public:
  // rx_time_us: the frame's receive time in us (any epoch, monotonic), used only by channels
  // configured with TimeSource::receive.
  virtual ChannelEvent on_frame(const CanFrame& in, uint64_t rx_time_us, CanFrame& out) = 0;
  ChannelEvent on_frame(const CanFrame& in, CanFrame& out) { return on_frame(in, 0, out); }
  virtual void stale(CanFrame& out) = 0;
  virtual FrameId input_id() const = 0;
  virtual FrameId output_id() const = 0;
  virtual OutputKind output_kind() const = 0;
  virtual ChannelCounters counters() const = 0;
  // No virtual value()/derivative() in double here: a vtable entry is linked whether or not it
  // is called, and would pull kilobytes of soft-double helpers into every firmware image that
  // holds a Channel. Channel<Codec> has them (non-virtual); the Linux node reaches them through
  // its own holder.

 protected:
  ChannelInterface() = default;
  ChannelInterface(const ChannelInterface&) = default;
  ChannelInterface& operator=(const ChannelInterface&) = default;
  ~ChannelInterface() = default;
};

// Flt: qsmf::Filter<V> (F, alpha, T), or qsmf::AutoFilter<V, K> for a filter that chooses its
// own F (the node's F = auto); Config::params is then its AutoParams.
template <class Codec, class Flt = qsmf::Filter<typename Codec::value_type>> class Channel final
    : public ChannelInterface {
 public:
  using codec_type = Codec;
  using value_type = typename Codec::value_type;
  using decoder_type = typename Codec::decoder_type;
  using filter_type = Flt;
  // What a codec brings besides decoding: what it publishes. Adding a codec is a local change.
  static_assert(
      requires(const typename Codec::config_type& c) {
        Codec::output_kind(c);        // OutputKind: the output frame's scales
        Codec::wire_per_unit(c);      // double: wire units (deg, cm) per codec unit
        Codec::default_output_id(c);  // FrameId: the output identifier without one configured
      },
      "a Channel codec says what it publishes: static output_kind(config), wire_per_unit(config) "
      "and default_output_id(config) (see EncoderCodec)");

  struct Config {
    typename decoder_type::Config decoder{};  // input identifier and plausibility limits
    typename Codec::config_type codec{};
    FrameId out{0, false};  // {0, false}: the protocol default for the kind
    // F, alpha, T (T should equal codec.T); an AutoFilter's AutoParams.
    typename StageSetup<Flt>::config params = StageSetup<Flt>::default_config();
    // Start the filter at the first sample (x1 = u0, x2 = 0) instead of at rest at 0, so the
    // output does not ramp from 0 to the sensor's first reading.
    bool start_at_first_sample = true;
    // > 0: the output's derivative is the velocity stage's (a Kalman filter of this ratio, 1/s^2,
    // on x1; filter_stage.hpp), not qsmf's x2. Float and double only.
    double velocity_ratio = 0;
    // > 0 with velocity_ratio: the gated stage's instead (the Kalman filter on the sample, taking
    // it where |u - x1| <= velocity_gate, input units; qsmf/gated_stage.hpp).
    double velocity_gate = 0;
  };

  constexpr explicit Channel(const Config& c)
      : cfg_(c),
        decoder_(c.decoder),
        codec_(c.codec),
        stage_(c.params, c.start_at_first_sample, c.velocity_ratio, c.velocity_gate) {
    if (cfg_.out.id == 0 && !cfg_.out.extended) cfg_.out = Codec::default_output_id(c.codec);
    kind_ = Codec::output_kind(c.codec);
    const OutputScale os = output_scale(kind_);
    const double wpu = Codec::wire_per_unit(c.codec);
    value_out_ = output_scale_for<value_type>(wpu / os.value_lsb);
    derivative_out_ = output_scale_for<value_type>(wpu / os.derivative_lsb);
    if (!value_out_.ok() || !derivative_out_.ok()) scale_ok_ = false;
  }

  // Setup result: check before use. setup_error() names what is wrong, or is nullptr.
  constexpr bool ok() const { return setup_error() == nullptr; }
  constexpr const char* setup_error() const {
    if (codec_.status() != CodecStatus::ok) return to_string(codec_.status());
    if (stage_.status() != Status::ok) return qsmf::to_string(stage_.status());
    if (!scale_ok_) return "the output scale does not fit the fixed-point format";
    if (!cfg_.out.id_valid_for_format()) return "output identifier out of range for its format";
    return nullptr;
  }
  constexpr CodecStatus codec_status() const { return codec_.status(); }
  constexpr Status filter_status() const { return stage_.status(); }

  using ChannelInterface::on_frame;
  ChannelEvent on_frame(const CanFrame& in, uint64_t rx_time_us, CanFrame& out) override {
    ChannelEvent ev;
    const auto d = decoder_.decode(in);
    ev.reject = d.reject;
    ev.lost = d.lost;
    if (d.lost != 0) stage_.mark(out_status::lost);
    if (!d.ok()) {
      // An out-of-range frame is authentic (CRC and counter good): the codec follows it.
      if (d.reject == Reject::out_of_range) codec_.resync(d.msg, rx_time_us);
      if (d.reject != Reject::wrong_id) stage_.mark(out_status::rejected);
      return ev;
    }
    const Sample<value_type> s = codec_.update(d.msg, d.lost, rx_time_us);
    ev.kind = s.kind;
    if (s.kind == SampleKind::none) return ev;
    uint8_t flags = s.saturated ? out_status::saturated : 0;
    if (s.kind == SampleKind::hold) {
      ev.filter_rejected = true;
      flags |= stage_.hold();
    } else {
      const uint8_t took = stage_.take(s.value, s.dt_us, s.periods);
      ev.filter_rejected = (took & out_status::rejected) != 0;
      flags |= took;
    }
    out = stage_.publish_qsmf(cfg_.out, value_out_, derivative_out_, flags);
    ev.published = true;
    return ev;
  }

  void stale(CanFrame& out) override {
    stage_.count_stale();
    out = stage_.publish_qsmf(cfg_.out, value_out_, derivative_out_, out_status::stale);
  }

  FrameId input_id() const override { return cfg_.decoder.id; }
  FrameId output_id() const override { return cfg_.out; }
  OutputKind output_kind() const override { return kind_; }
  ChannelCounters counters() const override {
    ChannelCounters c = stage_.counters();
    c.decode = decoder_.counters();
    return c;
  }
  // The filtered value in the codec's unit (deg, rad, cm) and its derivative (unit/s): the one
  // the output publishes (qsmf's x2, or the velocity stage's).
  double value() const { return double(Scale<value_type>::to_real(filter().value())); }
  double derivative() const { return double(Scale<value_type>::to_real(stage_.velocity())); }

  constexpr const filter_type& filter() const { return stage_.filter(); }
  // Samples the gated stage coasted through (velocity_gate: outside the gate; 0 without it).
  constexpr uint32_t velocity_coasted() const { return stage_.coasted(); }
  constexpr const Codec& codec() const { return codec_; }
  constexpr Codec& codec() { return codec_; }  // e.g. UltrasonicCodec::set_temperature
  constexpr const Config& config() const { return cfg_; }

 private:
  Config cfg_;
  decoder_type decoder_;
  Codec codec_;
  FilterStage<value_type, Flt> stage_;
  Scale<value_type> value_out_{};
  Scale<value_type> derivative_out_{};
  OutputKind kind_ = OutputKind::encoder_angle;
  bool scale_ok_ = true;
};

}  // namespace qsmf::hal
