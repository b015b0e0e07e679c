#pragma once
// The hal::Channel configuration of a [channel] section: how the node builds each channel, and
// how qsmf-tune decodes a channel's frames exactly as the node would (channel_samples.hpp).
#include "config.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/dbc_channel.hpp"

namespace qsmf::node {

inline hal::TimeSource time_of(const ChannelConfig& c) {
  if (!c.from_timestamps) return hal::TimeSource::nominal;
  return c.receive_timestamps ? hal::TimeSource::receive : hal::TimeSource::sensor;
}

// The fields every sensor's channel takes alike from its ChannelConfig.
template <class Ch>
typename Ch::Config common_config(typename Ch::Config k, const ChannelConfig& c) {
  k.decoder.id = c.input;
  k.codec.T = c.T;
  k.codec.time = time_of(c);
  k.out = c.output;
  k.params = {c.F, c.alpha, c.T};
  k.start_at_first_sample = c.start_at_first_sample;
  return k;
}

template <class V>
typename hal::Channel<hal::EncoderCodec<V>>::Config encoder_config(const ChannelConfig& c) {
  using Ch = hal::Channel<hal::EncoderCodec<V>>;
  typename Ch::Config k;
  k.decoder.max_abs_delta = c.max_abs_delta;
  k.codec.counts_per_rev = c.counts_per_rev;
  k.codec.unit = c.unit;
  k.codec.mode = c.mode;
  return common_config<Ch>(k, c);
}

template <class V>
typename hal::Channel<hal::UltrasonicCodec<V>>::Config ultrasonic_config(const ChannelConfig& c) {
  using Ch = hal::Channel<hal::UltrasonicCodec<V>>;
  typename Ch::Config k;
  k.decoder.max_echo_us = c.max_echo_us;
  k.codec.temperature_c = c.temperature_c;
  k.codec.max_range_cm = c.max_range_cm;
  k.codec.no_echo = c.no_echo;
  return common_config<Ch>(k, c);
}

// sensor = dbc: no codec; the DbcSource the config resolved decodes the message.
template <class V> typename hal::DbcChannel<V>::Config dbc_config(const ChannelConfig& c) {
  typename hal::DbcChannel<V>::Config k;
  k.in = c.dbc_in;
  k.time = c.from_timestamps ? hal::TimeSource::receive : hal::TimeSource::nominal;
  if (c.dbc_output_message) {
    k.format = hal::DbcOutputFormat::dbc;
    k.dbc_out = c.dbc_out;
  } else {
    k.format = hal::DbcOutputFormat::qsmf;
    k.out = c.output;
    k.value_lsb = c.value_lsb;
    k.derivative_lsb = c.derivative_lsb;
  }
  k.params = {c.F, c.alpha, c.T};
  k.start_at_first_sample = c.start_at_first_sample;
  return k;
}

}  // namespace qsmf::node
