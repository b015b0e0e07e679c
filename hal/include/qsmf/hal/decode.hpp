#pragma once
// Decoders that never trust a frame. Checks run in this order, and the first that fails is the
// reason: identifier, frame format (RTR, error, FD, 11/29-bit), length, CRC, alive counter
// (repeated), value range. Lost frames (alive-counter gaps) do not reject: the frame is good, the
// gap is counted. Nothing rejected reaches a filter.
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/crc8.hpp"
#include "qsmf/hal/messages.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/reject.hpp"
#include "qsmf/hal/rolling_counter.hpp"

namespace qsmf::hal {

// Identifier, format, length and CRC: everything that needs no history.
constexpr Reject check_frame(const CanFrame& f, FrameId expect, uint8_t len) {
  if (f.error) return Reject::wrong_format;  // its id holds error classes, not an identifier
  if (f.id != expect.id) return Reject::wrong_id;
  if (f.extended != expect.extended) return Reject::wrong_format;  // 11/29-bit mismatch
  if (f.rtr || f.fd) return Reject::wrong_format;
  if (f.len != len) return Reject::wrong_length;
  const uint8_t n = uint8_t(len - 1u);
  if (frame_crc8(crc_data_id(f.id, f.extended), f.data, n) != f.data[n]) return Reject::bad_crc;
  return Reject::none;
}

// Stateless parse: check_frame, then the fields. msg is written only when the result is none.
constexpr Reject parse(const CanFrame& f, FrameId expect, EncoderMsg& msg) {
  const Reject r = check_frame(f, expect, encoder_layout::len);
  if (r != Reject::none) return r;
  msg.count = load_u32_le(f.data + encoder_layout::count);
  msg.timestamp_us = load_u16_le(f.data + encoder_layout::timestamp);
  msg.alive = f.data[encoder_layout::alive];
  return Reject::none;
}
constexpr Reject parse(const CanFrame& f, FrameId expect, UltrasonicMsg& msg) {
  const Reject r = check_frame(f, expect, ultrasonic_layout::len);
  if (r != Reject::none) return r;
  msg.echo_us = load_u16_le(f.data + ultrasonic_layout::echo);
  msg.timestamp_us = load_u16_le(f.data + ultrasonic_layout::timestamp);
  msg.alive = f.data[ultrasonic_layout::alive];
  return Reject::none;
}
constexpr Reject parse(const CanFrame& f, FrameId expect, OutputMsg& msg) {
  const Reject r = check_frame(f, expect, output_layout::len);
  if (r != Reject::none) return r;
  msg.value = load_i24_le(f.data + output_layout::value);
  msg.derivative = load_i24_le(f.data + output_layout::derivative);
  msg.status = uint8_t(f.data[output_layout::status_alive] & 0x0Fu);
  msg.alive = uint8_t(f.data[output_layout::status_alive] >> 4);
  return Reject::none;
}
constexpr Reject parse(const CanFrame& f, FrameId expect, StatusMsg& msg) {
  const Reject r = check_frame(f, expect, status_layout::len);
  if (r != Reject::none) return r;
  if (f.data[status_layout::counter] >= status_counter_count) return Reject::out_of_range;
  msg.counter = StatusCounter(f.data[status_layout::counter]);
  msg.channel = f.data[status_layout::channel];
  msg.value = load_u32_le(f.data + status_layout::value);
  msg.alive = f.data[status_layout::alive];
  return Reject::none;
}

// Per-decoder counts. Counters saturate at 2^32 - 1 instead of wrapping, so "rejected" never
// looks smaller later.
struct DecodeCounters {
  uint32_t accepted = 0;
  uint32_t rejected[reject_reason_count] = {};  // indexed by Reject; [0] unused
  uint32_t lost = 0;                            // frames missing by alive-counter gaps

  constexpr uint32_t rejected_by(Reject r) const { return rejected[uint8_t(r)]; }
  constexpr uint32_t rejected_total() const {
    uint32_t s = 0;
    for (uint8_t i = 1; i < reject_reason_count; ++i) s = qsmf::detail::sat_add(s, rejected[i]);
    return s;
  }
  constexpr void count(Reject r, uint32_t lost_frames) {
    qsmf::detail::sat_inc(r == Reject::none ? accepted : rejected[uint8_t(r)]);
    lost = qsmf::detail::sat_add(lost, lost_frames);
  }
};

template <class Msg> struct Decoded {
  Reject reject = Reject::none;
  uint32_t lost = 0;  // frames lost just before this one (alive-counter gap)
  Msg msg{};
  constexpr bool ok() const { return reject == Reject::none; }
};

// Encoder frames. max_abs_delta bounds |count - previous count| (signed difference, so it
// survives wrap-around): a larger jump is out_of_range. Rejected frames leave the history alone,
// except that an out_of_range frame re-primes it (its CRC was good, so the sensor did jump: the
// next frame is compared with this one, not with a count that is no longer true).
class EncoderDecoder {
 public:
  struct Config {
    FrameId id = default_encoder_id;
    uint32_t max_abs_delta = 0x7FFFFFFFu;  // counts per frame; 0x7FFFFFFF = any
  };
  constexpr explicit EncoderDecoder(const Config& c) : cfg_(c) {}

  constexpr Decoded<EncoderMsg> decode(const CanFrame& f) {
    Decoded<EncoderMsg> d;
    d.reject = parse(f, cfg_.id, d.msg);
    if (d.ok() && !alive_.accept(d.msg.alive, d.lost)) d.reject = Reject::repeated;
    if (d.ok()) {
      if (have_count_) {
        const uint32_t diff = d.msg.count - last_count_;
        const uint32_t mag = (diff & 0x80000000u) != 0 ? 0u - diff : diff;
        // The largest plausible jump grows with the frames lost in between.
        const uint64_t limit = uint64_t(cfg_.max_abs_delta) * (uint64_t(d.lost) + 1u);
        if (uint64_t(mag) > limit) d.reject = Reject::out_of_range;
      }
      last_count_ = d.msg.count;
      have_count_ = true;
    }
    counters_.count(d.reject, d.lost);
    return d;
  }
  constexpr void reset() {
    alive_.reset();
    have_count_ = false;
  }
  constexpr const DecodeCounters& counters() const { return counters_; }
  constexpr const Config& config() const { return cfg_; }

 private:
  Config cfg_;
  RollingCounter<8> alive_{};
  uint32_t last_count_ = 0;
  bool have_count_ = false;
  DecodeCounters counters_{};
};

// Ultrasonic frames: an echo time above max_echo_us (and not the no_echo marker) is out_of_range.
class UltrasonicDecoder {
 public:
  struct Config {
    FrameId id = default_ultrasonic_id;
    uint16_t max_echo_us = 60000;  // about 10 m at 20 degC
  };
  constexpr explicit UltrasonicDecoder(const Config& c) : cfg_(c) {}

  constexpr Decoded<UltrasonicMsg> decode(const CanFrame& f) {
    Decoded<UltrasonicMsg> d;
    d.reject = parse(f, cfg_.id, d.msg);
    if (d.ok() && !alive_.accept(d.msg.alive, d.lost)) d.reject = Reject::repeated;
    if (d.ok() && d.msg.has_echo() && d.msg.echo_us > cfg_.max_echo_us)
      d.reject = Reject::out_of_range;
    counters_.count(d.reject, d.lost);
    return d;
  }
  constexpr void reset() { alive_.reset(); }
  constexpr const DecodeCounters& counters() const { return counters_; }
  constexpr const Config& config() const { return cfg_; }

 private:
  Config cfg_;
  RollingCounter<8> alive_{};
  DecodeCounters counters_{};
};

// Output frames, for consumers (the sim's listener, tests): 4-bit alive counter.
class OutputDecoder {
 public:
  constexpr explicit OutputDecoder(FrameId id) : id_(id) {}
  constexpr Decoded<OutputMsg> decode(const CanFrame& f) {
    Decoded<OutputMsg> d;
    d.reject = parse(f, id_, d.msg);
    if (d.ok() && !alive_.accept(d.msg.alive, d.lost)) d.reject = Reject::repeated;
    counters_.count(d.reject, d.lost);
    return d;
  }
  constexpr const DecodeCounters& counters() const { return counters_; }

 private:
  FrameId id_;
  RollingCounter<4> alive_{};
  DecodeCounters counters_{};
};

}  // namespace qsmf::hal
