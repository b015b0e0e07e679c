#pragma once
// Sample<V>: what a sensor codec hands to the filter, one per accepted frame.
#include <stdint.h>

namespace qsmf::hal {

enum class SampleKind : uint8_t {
  none = 0,    // nothing to filter yet (e.g. the first encoder frame in velocity mode primes)
  sample = 1,  // value is a new sample: step the filter
  hold = 2,  // no sample this period (no echo configured as "no sample", dt of 0): the filter holds
};

// How the time between samples is known.
enum class TimeSource : uint8_t {
  nominal = 0,  // T from the config; a gap of k lost frames counts as (k + 1) * T
  sensor = 1,   // the sensor's own timestamp field (us, wrapping 16 bit): dt = difference mod 2^16
  receive = 2,  // the receive time the caller passes (e.g. SO_TIMESTAMPNS / 1000, or a log's time)
};

template <class V> struct Sample {
  V value{};
  SampleKind kind = SampleKind::none;
  bool saturated = false;  // value was clipped to V's range (fixed point only)
  uint32_t periods = 1;    // nominal periods since the previous sample (lost + 1)
  uint32_t dt_us = 0;      // time since the previous frame (TimeSource sensor/receive), else 0
};

// The time between frames for TimeSource sensor and receive. Sensor timestamps wrap at 2^16 us, so
// their difference is taken mod 2^16 (right while frames are less than 65.5 ms apart). A receive
// time that goes backwards (a replayed log) gives 0, which the codecs turn into a hold.
class SampleClock {
 public:
  constexpr uint32_t tick(TimeSource src, uint16_t sensor_us, uint64_t rx_us) {
    uint32_t dt = 0;
    if (have_) {
      if (src == TimeSource::sensor) {
        dt = uint16_t(sensor_us - last_sensor_);
      } else if (src == TimeSource::receive && rx_us > last_rx_) {
        const uint64_t d = rx_us - last_rx_;
        dt = d > 0xFFFFFFFFu ? 0xFFFFFFFFu : uint32_t(d);
      }
    }
    last_sensor_ = sensor_us;
    last_rx_ = rx_us;
    have_ = true;
    return dt;
  }
  constexpr bool primed() const { return have_; }
  constexpr void reset() { have_ = false; }

 private:
  uint64_t last_rx_ = 0;
  uint16_t last_sensor_ = 0;
  bool have_ = false;
};

}  // namespace qsmf::hal
