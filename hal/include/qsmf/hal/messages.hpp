#pragma once
// The payload of each qsmf frame as plain fields (no scaling applied). encode.hpp turns them into
// CanFrames, decode.hpp turns CanFrames back after checking everything.
#include <stdint.h>

#include "qsmf/hal/protocol.hpp"

namespace qsmf::hal {

struct EncoderMsg {
  uint32_t count = 0;         // raw count, wraps
  uint16_t timestamp_us = 0;  // sensor clock, wraps
  uint8_t alive = 0;          // mod 256
};

struct UltrasonicMsg {
  uint16_t echo_us = 0;       // round-trip time, or no_echo (0xFFFF)
  uint16_t timestamp_us = 0;  // sensor clock, wraps
  uint8_t alive = 0;          // mod 256
  constexpr bool has_echo() const { return echo_us != no_echo; }
};

struct OutputMsg {
  int32_t value = 0;       // int24 raw, see output_scale()
  int32_t derivative = 0;  // int24 raw
  uint8_t status = 0;      // out_status bits (low nibble)
  uint8_t alive = 0;       // mod 16
};

struct StatusMsg {
  StatusCounter counter = StatusCounter::frames_in;
  uint8_t channel = status_channel_node;
  uint32_t value = 0;
  uint8_t alive = 0;  // mod 256
};

}  // namespace qsmf::hal
