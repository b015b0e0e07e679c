#pragma once
// DbcChannel<V>: one DBC-described signal end to end, allocation-free, the way Channel<Codec>
// does it for qsmf's own sensor frames (channel.hpp): DbcDecoder (never trusts a frame) ->
// physical value -> qsmf filter (float, double or fixed point, chosen by V) -> output frame,
// either qsmf's own output layout (int24 value and derivative at a configured LSB, status bits,
// 4-bit alive counter, CRC-8: PROTOCOL.md) or a DBC-described message (dbc_output.hpp).
//
//   using Ch = qsmf::hal::DbcChannel<float>;
//   Ch::Config c;  c.in = source;  c.params = {20.0, 4.0, 0.01};
//   c.out = {0x300, false};  c.value_lsb = 0.001;  c.derivative_lsb = 0.01;
//   Ch ch{c};  if (!ch.ok()) puts(ch.setup_error());
//   if (ch.on_frame(in, rx_time_us, out).published) send(out);
//
// What a frame does, as in Channel: a frame the decoder rejects publishes nothing and sets the
// Rejected bit of the next output (a value that is NaN, infinite or outside the signal's
// [min|max] is rejected as out_of_range: it never reaches the filter); rolling-counter gaps set
// Lost; an accepted frame whose multiplexor selects another signal changes nothing but the
// counter (SampleKind::none, nothing published); a sample publishes one output; a receive time
// equal to the previous one is a hold. stale() publishes the held state with the Stale bit.
// The physical value is computed in double on every policy (dbc_signal.hpp); a fixed-point
// channel converts it with saturation (the Saturated bit says so).
#include <stdint.h>

#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/dbc_output.hpp"
#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/filter_stage.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/sample.hpp"
#include "qsmf/hal/scale.hpp"
#include "qsmf/params.hpp"
#include "qsmf/q.hpp"
#include "qsmf/status.hpp"

namespace qsmf::hal {

enum class DbcOutputFormat : uint8_t {
  qsmf = 0,  // qsmf's output frame (PROTOCOL.md) with the channel's value_lsb / derivative_lsb
  dbc = 1,   // a DBC-described message (DbcOutput)
};

// A DbcChannel's setup, whatever its V (so a host can hold one and build the channel later).
struct DbcChannelConfig {
  DbcSource in{};
  TimeSource time = TimeSource::nominal;  // nominal or receive (a DBC signal has no sensor time)
  DbcOutputFormat format = DbcOutputFormat::qsmf;
  FrameId out{0x300, false};      // qsmf format: the output identifier
  double value_lsb = 0.001;       // qsmf format: physical units per LSB of the int24 value
  double derivative_lsb = 0.001;  // ... and of the derivative (units/s)
  DbcOutput dbc_out{};            // dbc format
  Params<double> params{100.0, 2.0, 0.01};  // F, alpha, T (the nominal period, s)
  bool start_at_first_sample = true;
  double velocity_ratio = 0;  // > 0: the velocity stage's velocity is published (channel.hpp)
  double velocity_gate = 0;   // > 0 with velocity_ratio: the gated stage's (channel.hpp)
};

// Flt: qsmf::Filter<V> set up from Config::params, or qsmf::AutoFilter<V, K> (the node's
// F = auto) from the AutoParams the two-argument constructor takes instead.
template <class V, class Flt = qsmf::Filter<V>> class DbcChannel final : public ChannelInterface {
 public:
  using value_type = V;
  using filter_type = Flt;
  using Config = DbcChannelConfig;

  constexpr explicit DbcChannel(const Config& c) : DbcChannel(c, c.params) {}
  constexpr DbcChannel(const Config& c, const typename StageSetup<Flt>::config& filter)
      : cfg_(c),
        decoder_(c.in),
        stage_(filter, c.start_at_first_sample, c.velocity_ratio, c.velocity_gate) {
    if (c.format == DbcOutputFormat::qsmf && c.value_lsb > 0 && c.derivative_lsb > 0) {
      value_out_ = output_scale_for<V>(1.0 / c.value_lsb);
      derivative_out_ = output_scale_for<V>(1.0 / c.derivative_lsb);
    }
  }

  constexpr bool ok() const { return setup_error() == nullptr; }
  constexpr const char* setup_error() const {
    if (const char* e = decoder_.setup_error()) return e;
    if (cfg_.time == TimeSource::sensor)
      return "a DBC signal has no sensor time field: use the nominal T or the receive time";
    if (is_q<V> && cfg_.time != TimeSource::nominal) return to_string(CodecStatus::bad_time_source);
    if (stage_.status() != Status::ok) return qsmf::to_string(stage_.status());
    if (cfg_.format == DbcOutputFormat::qsmf) {
      if (!cfg_.out.id_valid_for_format()) return "output identifier out of range for its format";
      if (!(cfg_.value_lsb > 0 && cfg_.value_lsb < 1e300) ||
          !(cfg_.derivative_lsb > 0 && cfg_.derivative_lsb < 1e300))
        return "the output value and derivative LSBs must be finite and > 0";
      if (!value_out_.ok() || !derivative_out_.ok())
        return "the output scale does not fit the fixed-point format";
    } else if (const char* e = hal::setup_error(cfg_.dbc_out)) {
      return e;
    }
    return nullptr;
  }

  using ChannelInterface::on_frame;
  ChannelEvent on_frame(const CanFrame& in, uint64_t rx_time_us, CanFrame& out) override {
    ChannelEvent ev;
    const DbcReading r = decoder_.decode(in);
    ev.reject = r.reject;
    ev.lost = r.lost;
    if (r.lost != 0) stage_.mark(out_status::lost);
    if (!r.ok()) {
      // An out-of-range value came in an authentic frame: the clock follows it, as the codecs
      // resync on theirs, so the next interval is measured from this frame.
      if (r.reject == Reject::out_of_range) clock_.tick(cfg_.time, 0, rx_time_us);
      if (r.reject != Reject::wrong_id) stage_.mark(out_status::rejected);
      return ev;
    }
    if (!r.selected) return ev;  // the multiplexor selects another signal
    const bool first = !clock_.primed();
    const uint32_t dt_us = clock_.tick(cfg_.time, 0, rx_time_us);
    uint8_t flags = 0;
    if (cfg_.time != TimeSource::nominal && !first && dt_us == 0) {
      ev.kind = SampleKind::hold;  // no time passed: the filter cannot step
      ev.filter_rejected = true;
      flags |= stage_.hold();
    } else {
      ev.kind = SampleKind::sample;
      bool sat = false;
      const V u = to_value(r.value, sat);
      if (sat) flags |= out_status::saturated;
      const uint8_t took = stage_.take(u, dt_us, r.lost + 1u);
      ev.filter_rejected = (took & out_status::rejected) != 0;
      flags |= took;
    }
    publish(flags, out);
    ev.published = true;
    return ev;
  }

  void stale(CanFrame& out) override {
    stage_.count_stale();
    publish(out_status::stale, out);
  }

  FrameId input_id() const override { return cfg_.in.id; }
  FrameId output_id() const override {
    return cfg_.format == DbcOutputFormat::qsmf ? cfg_.out : cfg_.dbc_out.id;
  }
  OutputKind output_kind() const override {
    return cfg_.format == DbcOutputFormat::qsmf ? OutputKind::scaled : OutputKind::dbc_message;
  }
  ChannelCounters counters() const override {
    ChannelCounters c = stage_.counters();
    c.decode = decoder_.counters();
    return c;
  }
  // Accepted frames whose multiplexor selected another signal.
  constexpr uint32_t not_selected() const { return decoder_.not_selected(); }
  // The filtered value in the signal's unit and its derivative (unit/s): the one published.
  double value() const { return double(Scale<V>::to_real(filter().value())); }
  double derivative() const { return double(Scale<V>::to_real(stage_.velocity())); }
  constexpr const filter_type& filter() const { return stage_.filter(); }
  // Samples the gated stage coasted through (velocity_gate: outside the gate; 0 without it).
  constexpr uint32_t velocity_coasted() const { return stage_.coasted(); }
  constexpr const Config& config() const { return cfg_; }

 private:
  // The physical value as V. float: clamped to the float range first (a double beyond it has no
  // float: converting it would be undefined); the filter then refuses |u| > max/4 itself.
  static constexpr V to_value(double x, bool& sat) {
    if constexpr (is_q<V>) {
      const double scaled = x * double(int64_t(1) << V::frac_bits);
      if (scaled > double(V::raw_max) || scaled < double(V::raw_min)) sat = true;
      return V::from_double(x);
    } else {
      constexpr double lim = double(__FLT_MAX__);
      if (sizeof(V) < sizeof(double) && (x > lim || x < -lim)) {
        sat = true;
        return V(x > 0 ? lim : -lim);
      }
      return V(x);
    }
  }

  void publish(uint8_t flags, CanFrame& out) {
    if (cfg_.format == DbcOutputFormat::qsmf) {
      out = stage_.publish_qsmf(cfg_.out, value_out_, derivative_out_, flags);
      return;
    }
    // The DBC signals' own clamping decides saturation; the status signal gets it too.
    bool sat = false;
    const uint8_t status = stage_.output_status(flags);
    CanFrame f = hal::encode(cfg_.dbc_out, value(), derivative(), status, stage_.alive(), sat);
    if (sat && cfg_.dbc_out.has_status)
      insert_raw(cfg_.dbc_out.status, uint64_t(status | out_status::saturated), f.data);
    stage_.published(sat || (status & out_status::saturated) != 0);
    out = f;
  }

  Config cfg_;
  DbcDecoder decoder_;
  FilterStage<V, Flt> stage_;  // the filter, its start and steps, the output's status and counters
  Scale<V> value_out_{};
  Scale<V> derivative_out_{};
  SampleClock clock_{};
};

}  // namespace qsmf::hal
