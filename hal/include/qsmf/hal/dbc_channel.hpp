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

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/fixed_filter.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/dbc_output.hpp"
#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/encode.hpp"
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

template <class V> class DbcChannel final : public ChannelInterface {
 public:
  using value_type = V;
  using filter_type = qsmf::Filter<V>;

  struct Config {
    DbcSource in{};
    TimeSource time = TimeSource::nominal;  // nominal or receive (a DBC signal has no sensor time)
    DbcOutputFormat format = DbcOutputFormat::qsmf;
    FrameId out{0x300, false};      // qsmf format: the output identifier
    double value_lsb = 0.001;       // qsmf format: physical units per LSB of the int24 value
    double derivative_lsb = 0.001;  // ... and of the derivative (units/s)
    DbcOutput dbc_out{};            // dbc format
    Params<double> params{100.0, 2.0, 0.01};  // F, alpha, T (the nominal period, s)
    bool start_at_first_sample = true;
  };

  constexpr explicit DbcChannel(const Config& c)
      : cfg_(c), decoder_(c.in), filter_(detail::FilterSetup<V>::params(c.params)) {
    filter_status_ = detail::FilterSetup<V>::validate(c.params);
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
    if (filter_status_ != Status::ok) return qsmf::to_string(filter_status_);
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
    if (r.lost != 0) pending_ |= out_status::lost;
    if (!r.ok()) {
      // An out-of-range value came in an authentic frame: the clock follows it, as the codecs
      // resync on theirs, so the next interval is measured from this frame.
      if (r.reject == Reject::out_of_range) clock_.tick(cfg_.time, 0, rx_time_us);
      if (r.reject != Reject::wrong_id) pending_ |= out_status::rejected;
      return ev;
    }
    if (!r.selected) return ev;  // the multiplexor selects another signal
    const bool first = !clock_.primed();
    const uint32_t dt_us = clock_.tick(cfg_.time, 0, rx_time_us);
    uint8_t flags = 0;
    if (cfg_.time != TimeSource::nominal && !first && dt_us == 0) {
      ev.kind = SampleKind::hold;  // no time passed: the filter cannot step
      ev.filter_rejected = true;
      flags |= out_status::rejected;
    } else {
      ev.kind = SampleKind::sample;
      bool sat = false;
      const V u = to_value(r.value, sat);
      if (sat) flags |= out_status::saturated;
      if (!started_ && cfg_.start_at_first_sample) {
        filter_.reset(u);
      } else {
        const uint32_t rej0 = filter_.rejected();
        const uint32_t sat0 = filter_.saturated();
        step(u, dt_us, r.lost + 1u);
        if (filter_.rejected() != rej0) {
          ev.filter_rejected = true;
          flags |= out_status::rejected;
        }
        if (filter_.saturated() != sat0) flags |= out_status::saturated;
      }
      started_ = true;
    }
    if (ev.filter_rejected) qsmf::detail::sat_inc(counters_.filter_rejected);
    publish(flags, out);
    ev.published = true;
    return ev;
  }

  void stale(CanFrame& out) override {
    qsmf::detail::sat_inc(counters_.stale);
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
    ChannelCounters c = counters_;
    c.decode = decoder_.counters();
    return c;
  }
  // Accepted frames whose multiplexor selected another signal.
  constexpr uint32_t not_selected() const { return decoder_.not_selected(); }
  // The filtered value in the signal's unit and its derivative (unit/s).
  double value() const { return double(Scale<V>::to_real(filter_.value())); }
  double derivative() const { return double(Scale<V>::to_real(filter_.derivative())); }
  constexpr const filter_type& filter() const { return filter_; }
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

  void step(V u, uint32_t dt_us, uint32_t periods) {
    if constexpr (is_q<V>) {
      filter_.step(u);  // fixed point: nominal T only (setup refused timestamps)
    } else {
      if (dt_us != 0)
        filter_.step(u, V(dt_us) * V(1e-6));
      else if (periods > 1)
        filter_.step(u, V(periods) * T_);
      else
        filter_.step(u);
    }
  }

  void publish(uint8_t flags, CanFrame& out) {
    bool sat = false;
    const uint8_t status = uint8_t(flags | pending_);
    if (cfg_.format == DbcOutputFormat::qsmf) {
      OutputMsg m;
      m.value = value_out_.to_int(filter_.value(), i24_min, i24_max, sat);
      m.derivative = derivative_out_.to_int(filter_.derivative(), i24_min, i24_max, sat);
      m.status = uint8_t(status | (sat ? out_status::saturated : 0));
      m.alive = uint8_t(alive_ & 0x0Fu);
      out = encode(cfg_.out, m);
      sat = (m.status & out_status::saturated) != 0;
    } else {
      // The DBC signals' own clamping decides saturation; the status signal gets it too.
      CanFrame f = hal::encode(cfg_.dbc_out, value(), derivative(), status, alive_, sat);
      if (sat && cfg_.dbc_out.has_status)
        insert_raw(cfg_.dbc_out.status, uint64_t(status | out_status::saturated), f.data);
      sat = sat || (status & out_status::saturated) != 0;
      out = f;
    }
    ++alive_;
    pending_ = 0;
    if (sat) qsmf::detail::sat_inc(counters_.saturated);
    qsmf::detail::sat_inc(counters_.frames_out);
  }

  Config cfg_;
  detail::StepReal<V> T_ = detail::StepReal<V>(cfg_.params.T);
  DbcDecoder decoder_;
  filter_type filter_;
  Scale<V> value_out_{};
  Scale<V> derivative_out_{};
  SampleClock clock_{};
  Status filter_status_ = Status::ok;
  bool started_ = false;
  uint8_t pending_ = 0;
  uint32_t alive_ = 0;  // qsmf frames use its low 4 bits; a DBC counter its low `length` bits
  ChannelCounters counters_{};
};

}  // namespace qsmf::hal
