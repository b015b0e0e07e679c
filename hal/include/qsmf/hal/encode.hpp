#pragma once
// Frame encoders for every qsmf frame: the node uses the output and status encoders, the sim and
// the tests use the sensor encoders to play sensors. Each one fills len, id, format and CRC.
#include <stdint.h>

#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/crc8.hpp"
#include "qsmf/hal/messages.hpp"
#include "qsmf/hal/protocol.hpp"

namespace qsmf::hal {

namespace detail {
constexpr CanFrame blank_frame(FrameId id, uint8_t len) {
  CanFrame f{};
  f.id = id.id;
  f.extended = id.extended;
  f.len = len;
  return f;
}
constexpr void seal(CanFrame& f) {  // CRC in the last byte
  const uint8_t n = uint8_t(f.len - 1u);
  f.data[n] = frame_crc8(crc_data_id(f.id, f.extended), f.data, n);
}
constexpr int32_t clamp_i24(int32_t v) {
  return v > i24_max ? i24_max : (v < i24_min ? i24_min : v);
}
}  // namespace detail

constexpr CanFrame encode(FrameId id, const EncoderMsg& m) {
  CanFrame f = detail::blank_frame(id, encoder_layout::len);
  store_u32_le(f.data + encoder_layout::count, m.count);
  store_u16_le(f.data + encoder_layout::timestamp, m.timestamp_us);
  f.data[encoder_layout::alive] = m.alive;
  detail::seal(f);
  return f;
}

constexpr CanFrame encode(FrameId id, const UltrasonicMsg& m) {
  CanFrame f = detail::blank_frame(id, ultrasonic_layout::len);
  store_u16_le(f.data + ultrasonic_layout::echo, m.echo_us);
  store_u16_le(f.data + ultrasonic_layout::timestamp, m.timestamp_us);
  f.data[ultrasonic_layout::alive] = m.alive;
  detail::seal(f);
  return f;
}

// value and derivative are clamped to int24 (the caller sets out_status::saturated when it had to
// clip: see Channel); status keeps its low nibble, alive its low nibble.
constexpr CanFrame encode(FrameId id, const OutputMsg& m) {
  CanFrame f = detail::blank_frame(id, output_layout::len);
  store_i24_le(f.data + output_layout::value, detail::clamp_i24(m.value));
  store_i24_le(f.data + output_layout::derivative, detail::clamp_i24(m.derivative));
  f.data[output_layout::status_alive] = uint8_t((m.status & 0x0Fu) | ((m.alive & 0x0Fu) << 4));
  detail::seal(f);
  return f;
}

constexpr CanFrame encode(FrameId id, const StatusMsg& m) {
  CanFrame f = detail::blank_frame(id, status_layout::len);
  f.data[status_layout::counter] = uint8_t(m.counter);
  f.data[status_layout::channel] = m.channel;
  store_u32_le(f.data + status_layout::value, m.value);
  f.data[status_layout::alive] = m.alive;
  detail::seal(f);
  return f;
}

}  // namespace qsmf::hal
