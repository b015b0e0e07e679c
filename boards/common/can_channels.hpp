#pragma once
// The CAN-node firmware's two channels, configured from the generated constants
// (can_frames.hpp, gen_can_frames.py): the firmware builds them for its policy, and
// tests/boards builds the very same Channel types on the host to compare outputs byte for byte.
#include "can_frames.hpp"
#include "qsmf/hal/channel.hpp"

namespace qsmf::board {

template <class V> using EncoderChannel = qsmf::hal::Channel<qsmf::hal::EncoderCodec<V>>;
template <class V> using UltrasonicChannel = qsmf::hal::Channel<qsmf::hal::UltrasonicCodec<V>>;

template <class V> constexpr typename EncoderChannel<V>::Config encoder_config() {
  namespace cf = qsmf::board::can_frames;
  typename EncoderChannel<V>::Config c;
  c.decoder.id = qsmf::hal::FrameId{cf::encoder_id, false};
  c.codec.counts_per_rev = cf::encoder_cpr;
  c.codec.mode = qsmf::hal::EncoderMode::velocity;
  c.codec.T = cf::encoder_T;
  c.params = qsmf::Params<double>{cf::encoder_F, cf::encoder_alpha, cf::encoder_T};
  return c;
}

template <class V> constexpr typename UltrasonicChannel<V>::Config ultrasonic_config() {
  namespace cf = qsmf::board::can_frames;
  typename UltrasonicChannel<V>::Config c;
  c.decoder.id = qsmf::hal::FrameId{cf::ultrasonic_id, false};
  c.decoder.max_echo_us = uint16_t(cf::ultrasonic_max_echo_us);
  c.codec.temperature_c = cf::ultrasonic_temperature_c;
  c.codec.max_range_cm = cf::ultrasonic_max_range_cm;
  c.codec.no_echo = qsmf::hal::NoEcho::max_range;
  c.codec.T = cf::ultrasonic_T;
  c.params = qsmf::Params<double>{cf::ultrasonic_F, cf::ultrasonic_alpha, cf::ultrasonic_T};
  return c;
}

}  // namespace qsmf::board
