#pragma once
// UltrasonicCodec<V>: round-trip echo time -> distance in cm, V = float, double or qsmf::Q.
//
//   c = 331.3 + 0.606 * theta  m/s  (theta: air temperature in degC, configurable at run time)
//   distance = c * t / 2, so with t in us and distance in cm: d = c * t * 5e-5 cm.
//
// No echo (the sensor heard nothing within its period, echo field 0xFFFF) is handled as the
// paper's sensor did, or not at all (NoEcho):
//   zero:      record 0 cm (the paper's first motion: negative impulses),
//   max_range: record the maximum range (the paper's second motion, 80 cm: positive impulses),
//   no_sample: produce no sample; the filter holds its output and the status says so.
// The first two are the impulsive noise the filter is there to remove.
#include <stdint.h>

#include "qsmf/hal/codec_status.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/messages.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/sample.hpp"
#include "qsmf/hal/scale.hpp"
#include "qsmf/q.hpp"

namespace qsmf::hal {

enum class NoEcho : uint8_t { zero = 0, max_range = 1, no_sample = 2 };

constexpr double speed_of_sound(double theta_c) { return 331.3 + 0.606 * theta_c; }

struct UltrasonicCodecConfig {
  double temperature_c = 20.0;
  double max_range_cm = 80.0;  // recorded for NoEcho::max_range (the paper's 80 cm)
  NoEcho no_echo = NoEcho::max_range;
  double T = 0.01;  // nominal sample period, s (the paper's T = 0.01 s)
  TimeSource time = TimeSource::nominal;
};

template <class V> class UltrasonicCodec {
 public:
  using value_type = V;
  using msg_type = UltrasonicMsg;
  using config_type = UltrasonicCodecConfig;
  using decoder_type = UltrasonicDecoder;

  constexpr explicit UltrasonicCodec(const UltrasonicCodecConfig& c) : cfg_(c) {
    if (!(c.T > 0 && c.T < 1e300)) {
      status_ = CodecStatus::bad_period;
      return;
    }
    if (!(c.max_range_cm > 0 && c.max_range_cm < 1e300)) {
      status_ = CodecStatus::bad_max_range;
      return;
    }
    if (is_q<V> && c.time != TimeSource::nominal) {
      status_ = CodecStatus::bad_time_source;
      return;
    }
    bool sat = false;
    const Scale<V> range = input_scale<V>(c.max_range_cm);
    max_range_ = range.from_int(1, 1u, sat);
    if (!range.ok() || sat) {
      status_ = CodecStatus::bad_range;
      return;
    }
    status_ = set_temperature(c.temperature_c);
  }

  // A new air temperature (setup path: uses double). Leaves the old one in place if refused.
  constexpr CodecStatus set_temperature(double theta_c) {
    const double c = speed_of_sound(theta_c);
    if (!(c > 0 && c < 1e300)) return CodecStatus::bad_temperature;
    const Scale<V> s = input_scale<V>(c * 5e-5);
    if (!s.ok()) return CodecStatus::bad_range;
    cm_per_us_ = s;
    cfg_.temperature_c = theta_c;
    return CodecStatus::ok;
  }

  // What a Channel publishes for this codec (channel.hpp): the distance, on the wire in cm.
  static constexpr OutputKind output_kind(const UltrasonicCodecConfig&) {
    return OutputKind::ultrasonic;
  }
  static constexpr double wire_per_unit(const UltrasonicCodecConfig&) { return 1.0; }
  static constexpr FrameId default_output_id(const UltrasonicCodecConfig&) {
    return default_ultrasonic_out_id;
  }

  constexpr CodecStatus status() const { return status_; }
  constexpr const UltrasonicCodecConfig& config() const { return cfg_; }

  // One accepted frame; rx_time_us is used only with TimeSource::receive.
  constexpr Sample<V> update(const UltrasonicMsg& m, uint32_t lost, uint64_t rx_time_us = 0) {
    Sample<V> s;
    s.periods = lost + 1u;
    const bool first = !clock_.primed();
    s.dt_us = clock_.tick(cfg_.time, m.timestamp_us, rx_time_us);
    if (cfg_.time != TimeSource::nominal && !first && s.dt_us == 0) {
      s.kind = SampleKind::hold;  // no time passed: the filter cannot step
      return s;
    }
    if (m.has_echo()) {
      s.value = cm_per_us_.from_int(m.echo_us, 1u, s.saturated);
      s.kind = SampleKind::sample;
      return s;
    }
    switch (cfg_.no_echo) {
      case NoEcho::zero:
        s.value = V{};
        s.kind = SampleKind::sample;
        break;
      case NoEcho::max_range:
        s.value = max_range_;
        s.kind = SampleKind::sample;
        break;
      case NoEcho::no_sample: s.kind = SampleKind::hold; break;
    }
    return s;
  }

  constexpr void resync(const UltrasonicMsg& m, uint64_t rx_time_us = 0) {
    clock_.tick(cfg_.time, m.timestamp_us, rx_time_us);
  }
  constexpr void reset() { clock_.reset(); }

 private:
  UltrasonicCodecConfig cfg_;
  CodecStatus status_ = CodecStatus::ok;
  Scale<V> cm_per_us_{};
  V max_range_{};
  SampleClock clock_{};
};

}  // namespace qsmf::hal
