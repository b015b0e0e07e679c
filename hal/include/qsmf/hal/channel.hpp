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

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/codec_status.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/encoder_codec.hpp"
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

struct ChannelCounters {
  DecodeCounters decode{};  // accepted, rejected by reason, lost
  uint32_t frames_out = 0;
  uint32_t filter_rejected = 0;  // samples the filter refused + holds (no echo as no sample)
  uint32_t saturated = 0;        // outputs with out_status::saturated
  uint32_t stale = 0;            // stale outputs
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

namespace detail {
template <class V> struct FilterSetup {  // float, double
  static constexpr Params<V> params(const Params<double>& p) {
    return {V(p.F), V(p.alpha), V(p.T)};
  }
  static constexpr Status validate(const Params<double>& p) { return qsmf::validate(params(p)); }
};
template <class Int, int Frac> struct FilterSetup<Q<Int, Frac>> {
  static constexpr Params<double> params(const Params<double>& p) { return p; }
  static constexpr Status validate(const Params<double>& p) {
    return validate_fixed<Q<Int, Frac>>(p);
  }
};

template <class V> struct StepReal_ { using type = V; };
template <class Int, int Frac> struct StepReal_<Q<Int, Frac>> { using type = double; };  // unused
template <class V> using StepReal = typename StepReal_<V>::type;

}  // namespace detail

template <class Codec> class Channel final : public ChannelInterface {
 public:
  using codec_type = Codec;
  using value_type = typename Codec::value_type;
  using decoder_type = typename Codec::decoder_type;
  using filter_type = qsmf::Filter<value_type>;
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
    FrameId out{0, false};                     // {0, false}: the protocol default for the kind
    Params<double> params{100.0, 2.0, 0.001};  // F, alpha, T (T should equal codec.T)
    // Start the filter at the first sample (x1 = u0, x2 = 0) instead of at rest at 0, so the
    // output does not ramp from 0 to the sensor's first reading.
    bool start_at_first_sample = true;
  };

  constexpr explicit Channel(const Config& c)
      : cfg_(c),
        decoder_(c.decoder),
        codec_(c.codec),
        filter_(detail::FilterSetup<value_type>::params(c.params)) {
    if (cfg_.out.id == 0 && !cfg_.out.extended) cfg_.out = Codec::default_output_id(c.codec);
    kind_ = Codec::output_kind(c.codec);
    const OutputScale os = output_scale(kind_);
    const double wpu = Codec::wire_per_unit(c.codec);
    value_out_ = output_scale_for<value_type>(wpu / os.value_lsb);
    derivative_out_ = output_scale_for<value_type>(wpu / os.derivative_lsb);
    filter_status_ = detail::FilterSetup<value_type>::validate(c.params);
    if (!value_out_.ok() || !derivative_out_.ok()) scale_ok_ = false;
  }

  // Setup result: check before use. setup_error() names what is wrong, or is nullptr.
  constexpr bool ok() const { return setup_error() == nullptr; }
  constexpr const char* setup_error() const {
    if (codec_.status() != CodecStatus::ok) return to_string(codec_.status());
    if (filter_status_ != Status::ok) return qsmf::to_string(filter_status_);
    if (!scale_ok_) return "the output scale does not fit the fixed-point format";
    if (!cfg_.out.id_valid_for_format()) return "output identifier out of range for its format";
    return nullptr;
  }
  constexpr CodecStatus codec_status() const { return codec_.status(); }
  constexpr Status filter_status() const { return filter_status_; }

  using ChannelInterface::on_frame;
  ChannelEvent on_frame(const CanFrame& in, uint64_t rx_time_us, CanFrame& out) override {
    ChannelEvent ev;
    const auto d = decoder_.decode(in);
    ev.reject = d.reject;
    ev.lost = d.lost;
    if (d.lost != 0) pending_ |= out_status::lost;
    if (!d.ok()) {
      // An out-of-range frame is authentic (CRC and counter good): the codec follows it.
      if (d.reject == Reject::out_of_range) codec_.resync(d.msg, rx_time_us);
      if (d.reject != Reject::wrong_id) pending_ |= out_status::rejected;
      return ev;
    }
    const Sample<value_type> s = codec_.update(d.msg, d.lost, rx_time_us);
    ev.kind = s.kind;
    if (s.kind == SampleKind::none) return ev;
    uint8_t flags = 0;
    if (s.saturated) flags |= out_status::saturated;
    if (s.kind == SampleKind::hold) {
      ev.filter_rejected = true;
      flags |= out_status::rejected;
    } else if (!started_ && cfg_.start_at_first_sample) {
      filter_.reset(s.value);
    } else {
      const uint32_t rej0 = filter_.rejected();
      const uint32_t sat0 = filter_.saturated();
      step(s);
      if (filter_.rejected() != rej0) {
        ev.filter_rejected = true;
        flags |= out_status::rejected;
      }
      if (filter_.saturated() != sat0) flags |= out_status::saturated;
    }
    if (s.kind == SampleKind::sample) started_ = true;
    if (ev.filter_rejected) qsmf::detail::sat_inc(counters_.filter_rejected);
    publish(flags, out);
    ev.published = true;
    return ev;
  }

  void stale(CanFrame& out) override {
    qsmf::detail::sat_inc(counters_.stale);
    publish(out_status::stale, out);
  }

  FrameId input_id() const override { return cfg_.decoder.id; }
  FrameId output_id() const override { return cfg_.out; }
  OutputKind output_kind() const override { return kind_; }
  ChannelCounters counters() const override {
    ChannelCounters c = counters_;
    c.decode = decoder_.counters();
    return c;
  }
  // The filtered value in the codec's unit (deg, rad, cm) and its derivative (unit/s).
  double value() const { return double(Scale<value_type>::to_real(filter_.value())); }
  double derivative() const { return double(Scale<value_type>::to_real(filter_.derivative())); }

  constexpr const filter_type& filter() const { return filter_; }
  constexpr const Codec& codec() const { return codec_; }
  constexpr Codec& codec() { return codec_; }  // e.g. UltrasonicCodec::set_temperature
  constexpr const Config& config() const { return cfg_; }

 private:
  void step(const Sample<value_type>& s) {
    if constexpr (is_q<value_type>) {
      filter_.step(s.value);  // fixed point: nominal T only (the codec refused timestamps)
    } else {
      using R = value_type;
      if (s.dt_us != 0)
        filter_.step(s.value, R(s.dt_us) * R(1e-6));
      else if (s.periods > 1)
        filter_.step(s.value, R(s.periods) * T_);
      else
        filter_.step(s.value);
    }
  }

  void publish(uint8_t flags, CanFrame& out) {
    bool sat = false;
    OutputMsg m;
    m.value = value_out_.to_int(filter_.value(), i24_min, i24_max, sat);
    m.derivative = derivative_out_.to_int(filter_.derivative(), i24_min, i24_max, sat);
    if (sat) flags |= out_status::saturated;
    m.status = uint8_t(flags | pending_);
    m.alive = alive_;
    alive_ = uint8_t((alive_ + 1u) & 0x0Fu);
    pending_ = 0;
    if ((m.status & out_status::saturated) != 0) qsmf::detail::sat_inc(counters_.saturated);
    qsmf::detail::sat_inc(counters_.frames_out);
    out = encode(cfg_.out, m);
  }

  Config cfg_;
  // T in the filter's own type, converted once, so a lost frame costs no double->float helper.
  detail::StepReal<value_type> T_ = detail::StepReal<value_type>(cfg_.params.T);
  decoder_type decoder_;
  Codec codec_;
  filter_type filter_;
  Scale<value_type> value_out_{};
  Scale<value_type> derivative_out_{};
  OutputKind kind_ = OutputKind::encoder_angle;
  Status filter_status_ = Status::ok;
  bool scale_ok_ = true;
  bool started_ = false;
  uint8_t pending_ = 0;
  uint8_t alive_ = 0;
  ChannelCounters counters_{};
};

}  // namespace qsmf::hal
