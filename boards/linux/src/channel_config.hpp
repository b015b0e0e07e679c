#pragma once
// The hal::Channel configuration of a [channel] section: how the node builds each channel, and
// how qsmf-tune decodes a channel's frames exactly as the node would (channel_samples.hpp). The
// sensor's own keys are already in the HAL's configs (ChannelConfig::encoder, ultrasonic, dbc);
// this adds the keys every sensor has.
#include "config.hpp"
#include "qsmf/auto_filter.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/dbc_channel.hpp"

namespace qsmf::node {

// ChannelConfig's default start (the encoder channel's) is every HAL channel's.
static_assert(hal::Channel<hal::UltrasonicCodec<double>>::Config{}.start_at_first_sample ==
                  hal::Channel<hal::EncoderCodec<double>>::Config{}.start_at_first_sample &&
              hal::DbcChannelConfig{}.start_at_first_sample ==
                  hal::Channel<hal::EncoderCodec<double>>::Config{}.start_at_first_sample);

inline hal::TimeSource time_of(const ChannelConfig& c) {
  if (!c.from_timestamps) return hal::TimeSource::nominal;
  return c.receive_timestamps ? hal::TimeSource::receive : hal::TimeSource::sensor;
}

// F = auto's filter: qsmf::AutoFilter with as many candidates as the host front ends' kind auto
// (the registry's auto_candidates; the node does not link the registry), started at c.F.
inline constexpr size_t auto_candidates = 8;
template <class V> using AutoFilterOf = qsmf::AutoFilter<V, auto_candidates>;
inline AutoParams<double> auto_params(const ChannelConfig& c) {
  AutoParams<double> p{{c.F, c.alpha, c.T}, c.F_min, c.F_max};
  p.objective = c.objective == TuneFor::derivative ? qsmf::AutoObjective::derivative
                                                   : qsmf::AutoObjective::value;
  p.search = c.search;
  return p;
}

// A sensor's HAL configs (decoder and codec) with the keys every sensor has.
template <class Ch, class Keys>
typename Ch::Config channel_config(const Keys& sensor, const ChannelConfig& c) {
  typename Ch::Config k;
  k.decoder = sensor.decoder;
  k.codec = sensor.codec;
  k.decoder.id = c.input;
  k.codec.T = c.T;
  k.codec.time = time_of(c);
  k.out = c.output;
  if constexpr (requires { k.params.F_min; })
    k.params = auto_params(c);  // Ch's filter is an AutoFilter
  else
    k.params = {c.F, c.alpha, c.T};
  k.start_at_first_sample = c.start_at_first_sample;
  k.velocity_ratio = c.velocity != Velocity::x2 ? c.velocity_ratio : 0;
  k.velocity_gate = c.velocity == Velocity::gated ? c.velocity_gate : 0;
  return k;
}

// Flt: the channel's filter, qsmf::Filter<V> or (F = auto) AutoFilterOf<V>.
template <class V, class Flt = qsmf::Filter<V>>
typename hal::Channel<hal::EncoderCodec<V>, Flt>::Config encoder_config(const ChannelConfig& c) {
  return channel_config<hal::Channel<hal::EncoderCodec<V>, Flt>>(c.encoder, c);
}

template <class V, class Flt = qsmf::Filter<V>>
typename hal::Channel<hal::UltrasonicCodec<V>, Flt>::Config ultrasonic_config(
    const ChannelConfig& c) {
  return channel_config<hal::Channel<hal::UltrasonicCodec<V>, Flt>>(c.ultrasonic, c);
}

// sensor = dbc: no codec; the DbcSource the config resolved decodes the message, and the output
// (format, LSBs, DBC message) is in dbc.channel already.
inline hal::DbcChannelConfig dbc_config(const ChannelConfig& c) {
  hal::DbcChannelConfig k = c.dbc.channel;
  k.time = c.from_timestamps ? hal::TimeSource::receive : hal::TimeSource::nominal;
  if (k.format == hal::DbcOutputFormat::qsmf) k.out = c.output;
  k.params = {c.F, c.alpha, c.T};
  k.start_at_first_sample = c.start_at_first_sample;
  k.velocity_ratio = c.velocity != Velocity::x2 ? c.velocity_ratio : 0;
  k.velocity_gate = c.velocity == Velocity::gated ? c.velocity_gate : 0;
  return k;
}

}  // namespace qsmf::node
