#pragma once
// EncoderCodec<V>: raw encoder counts -> angle and numerical-difference velocity, V = float,
// double or a qsmf::Q fixed-point type.
//
// Counts wrap at 2^32. The step between two frames is the signed difference of the unsigned counts,
// delta = int32(count - last) (modm's encoder_input idea): 0xFFFFFFFF -> 0x00000002 is +3 counts,
// whatever the absolute values, as long as the true motion between frames is below 2^31 counts.
// The position is the sum of the deltas in 64 bits, starting at the first count read as a signed
// int32, so an absolute encoder starting at 0xFFFFFFFF reads -1 count, not 4 billion.
//
// Two modes (EncoderMode):
//   velocity: the sample is the numerical-difference velocity delta / dt, as in the paper's
//             experiment 4.2; the filter's x1 is the smoothed velocity and x2 the acceleration.
//   angle:    the sample is the angle; x1 is the smoothed angle and x2 the velocity.
#include <stdint.h>

#include "qsmf/hal/codec_status.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/messages.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/sample.hpp"
#include "qsmf/hal/scale.hpp"
#include "qsmf/q.hpp"

namespace qsmf::hal {

enum class EncoderMode : uint8_t { velocity = 0, angle = 1 };
enum class AngleUnit : uint8_t { degrees = 0, radians = 1 };

inline constexpr double pi = 3.14159265358979323846;

// Degrees per unit, for converting to the wire's degrees.
constexpr double degrees_per(AngleUnit u) { return u == AngleUnit::degrees ? 1.0 : 180.0 / pi; }

// The signed step between two wrapping 32-bit counts, without implementation-defined conversion.
constexpr int32_t count_delta(uint32_t now, uint32_t before) {
  const uint32_t d = now - before;
  return (d & 0x80000000u) != 0 ? -int32_t(~d) - 1 : int32_t(d);
}

struct EncoderCodecConfig {
  uint32_t counts_per_rev = 4096;  // counts per revolution (quadrature edges, after x4 decoding)
  AngleUnit unit = AngleUnit::degrees;
  EncoderMode mode = EncoderMode::velocity;
  double T = 0.001;  // nominal sample period, s
  TimeSource time = TimeSource::nominal;
};

template <class V> class EncoderCodec {
 public:
  using value_type = V;
  using msg_type = EncoderMsg;
  using config_type = EncoderCodecConfig;
  using decoder_type = EncoderDecoder;

  constexpr explicit EncoderCodec(const EncoderCodecConfig& c) : cfg_(c) {
    if (c.counts_per_rev == 0) {
      status_ = CodecStatus::bad_counts_per_rev;
      return;
    }
    if (!(c.T > 0 && c.T < 1e300)) {
      status_ = CodecStatus::bad_period;
      return;
    }
    if (is_q<V> && c.time != TimeSource::nominal) {
      status_ = CodecStatus::bad_time_source;
      return;
    }
    const double full = c.unit == AngleUnit::degrees ? 360.0 : 2.0 * pi;
    unit_per_count_ = full / double(c.counts_per_rev);
    angle_ = input_scale<V>(unit_per_count_);
    velocity_ = input_scale<V>(unit_per_count_ / c.T);
    if (c.time != TimeSource::nominal) velocity_us_ = input_scale<V>(unit_per_count_ * 1e6);
    if (!angle_.ok() || !velocity_.ok() || (c.time != TimeSource::nominal && !velocity_us_.ok()))
      status_ = CodecStatus::bad_range;
  }

  // What a Channel publishes for this codec (channel.hpp): the angle or the velocity, on the
  // wire in degrees.
  static constexpr OutputKind output_kind(const EncoderCodecConfig& c) {
    return c.mode == EncoderMode::angle ? OutputKind::encoder_angle : OutputKind::encoder_velocity;
  }
  static constexpr double wire_per_unit(const EncoderCodecConfig& c) { return degrees_per(c.unit); }
  static constexpr FrameId default_output_id(const EncoderCodecConfig& c) {
    return c.mode == EncoderMode::angle ? default_encoder_angle_out_id
                                        : default_encoder_velocity_out_id;
  }

  constexpr CodecStatus status() const { return status_; }
  constexpr const EncoderCodecConfig& config() const { return cfg_; }
  constexpr double unit_per_count() const { return unit_per_count_; }

  // One accepted frame; lost = frames missing before it (from the decoder); rx_time_us is used
  // only with TimeSource::receive.
  constexpr Sample<V> update(const EncoderMsg& m, uint32_t lost, uint64_t rx_time_us = 0) {
    Sample<V> s;
    s.periods = lost + 1u;
    s.dt_us = clock_.tick(cfg_.time, m.timestamp_us, rx_time_us);
    if (!have_) {
      position_ = int64_t(count_delta(m.count, 0u));
      last_count_ = m.count;
      have_ = true;
      if (cfg_.mode == EncoderMode::angle) {
        s.value = angle_.from_int(position_, 1u, s.saturated);
        s.kind = SampleKind::sample;
      }
      return s;  // velocity mode: the first frame only primes
    }
    const int32_t delta = count_delta(m.count, last_count_);
    position_ += delta;
    last_count_ = m.count;
    if (cfg_.time != TimeSource::nominal && s.dt_us == 0) {
      s.kind = SampleKind::hold;  // no time passed: no velocity, and no step of the filter either
      return s;
    }
    if (cfg_.mode == EncoderMode::angle) {
      s.value = angle_.from_int(position_, 1u, s.saturated);
    } else if (cfg_.time != TimeSource::nominal) {
      s.value = velocity_us_.from_int(delta, s.dt_us, s.saturated);
    } else {
      s.value = velocity_.from_int(delta, s.periods, s.saturated);
    }
    s.kind = SampleKind::sample;
    return s;
  }

  // After a frame the decoder rejected as out_of_range (a jump): continue from its count without
  // producing a sample, so the next delta is measured from where the sensor really is.
  constexpr void resync(const EncoderMsg& m, uint64_t rx_time_us = 0) {
    if (!have_) position_ = int64_t(count_delta(m.count, 0u));
    last_count_ = m.count;
    have_ = true;
    clock_.tick(cfg_.time, m.timestamp_us, rx_time_us);
  }

  constexpr void reset() {
    have_ = false;
    position_ = 0;
    clock_.reset();
  }
  constexpr int64_t position_counts() const { return position_; }

 private:
  EncoderCodecConfig cfg_;
  CodecStatus status_ = CodecStatus::ok;
  double unit_per_count_ = 0;
  Scale<V> angle_{};        // counts -> unit
  Scale<V> velocity_{};     // counts per nominal period -> unit/s
  Scale<V> velocity_us_{};  // counts per us -> unit/s (sensor or receive time)
  int64_t position_ = 0;
  uint32_t last_count_ = 0;
  SampleClock clock_{};
  bool have_ = false;
};

}  // namespace qsmf::hal
