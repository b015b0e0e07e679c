#pragma once
// Sample<V>: what a sensor codec hands to the filter, one per accepted frame.
#include <stdint.h>

namespace qsmf::hal {

enum class SampleKind : uint8_t {
  none = 0,    // nothing to filter yet (e.g. the first encoder frame in velocity mode primes)
  sample = 1,  // value is a new sample: step the filter
  hold = 2,    // no sample this period (no echo configured as "no sample", dt of 0): the filter holds
};

// How the time between samples is known.
enum class TimeSource : uint8_t {
  nominal = 0,  // T from the config; a gap of k lost frames counts as (k + 1) * T
  sensor = 1,   // the sensor's own timestamp field (us, wrapping 16 bit): dt = difference mod 2^16
};

template <class V> struct Sample {
  V value{};
  SampleKind kind = SampleKind::none;
  bool saturated = false;  // value was clipped to V's range (fixed point only)
  uint32_t periods = 1;    // nominal periods since the previous sample (lost + 1)
  uint32_t dt_us = 0;      // sensor time since the previous sample (TimeSource::sensor), else 0
};

}  // namespace qsmf::hal
