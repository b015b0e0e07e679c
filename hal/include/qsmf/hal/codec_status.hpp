#pragma once
// CodecStatus: what a sensor codec's setup returns (only setup can fail, as in the core).
#include <stdint.h>

namespace qsmf::hal {

enum class CodecStatus : uint8_t {
  ok = 0,
  bad_counts_per_rev,  // 0
  bad_period,          // T not finite and > 0
  bad_range,           // a scale factor cannot be represented in V (fixed point)
  bad_time_source,  // sensor/receive time with a fixed-point V: the fixed filter has no step(u, dt)
  bad_temperature,  // speed of sound not finite and > 0 (temperature below -546 degC or NaN)
  bad_max_range,    // maximum range not finite and > 0
};

constexpr const char* to_string(CodecStatus s) {
  switch (s) {
    case CodecStatus::ok: return "ok";
    case CodecStatus::bad_counts_per_rev: return "counts per revolution must be > 0";
    case CodecStatus::bad_period: return "T must be finite and > 0";
    case CodecStatus::bad_range: return "a scale factor does not fit the fixed-point format";
    case CodecStatus::bad_time_source:
      return "timestamps (sensor or receive) need a float or double channel; fixed point runs at T";
    case CodecStatus::bad_temperature: return "temperature gives a speed of sound that is not > 0";
    case CodecStatus::bad_max_range: return "maximum range must be finite and > 0";
  }
  return "unknown codec status";
}

}  // namespace qsmf::hal
