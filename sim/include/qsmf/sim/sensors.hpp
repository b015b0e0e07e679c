#pragma once
// Sensor models: what the sensor sends (echo time, encoder count) and how the receiver decodes
// it. Decoding goes through the HAL's own codecs (hal/include/qsmf/hal/*_codec.hpp), so the sim's
// input is bit for bit what qsmf-node would filter after receiving the same frames.
#include <cmath>
#include <cstdint>

#include "qsmf/hal/encoder_codec.hpp"
#include "qsmf/hal/messages.hpp"
#include "qsmf/hal/ultrasonic_codec.hpp"

namespace qsmf::sim {

// Ultrasonic sensor side: distance (cm) -> round-trip echo time in whole microseconds.
struct UltrasonicModel {
  static constexpr uint32_t no_echo_us = hal::no_echo;
  double temperature_c;    // speed of sound c = 331.3 + 0.606 theta m/s
  double range_max_cm;     // echoes from farther than this do not come back within the period
  bool no_echo_reads_max;  // the paper's two configurations: no echo reads 0 cm or the maximum
  double T;

  double c() const { return hal::speed_of_sound(temperature_c); }
  uint32_t encode(double d_cm) const {
    if (!(d_cm > 0 && d_cm <= range_max_cm)) return no_echo_us;
    const double us = std::round(2.0 * d_cm * 1e-2 / c() * 1e6);
    return us >= double(no_echo_us) ? no_echo_us : uint32_t(us);
  }
  hal::UltrasonicCodecConfig codec_config() const {
    hal::UltrasonicCodecConfig k;
    k.temperature_c = temperature_c;
    k.max_range_cm = range_max_cm;
    k.no_echo = no_echo_reads_max ? hal::NoEcho::max_range : hal::NoEcho::zero;
    k.T = T;
    return k;
  }
};

// Encoder sensor side: angle (deg) -> a wrapping 32-bit count.
struct EncoderModel {
  uint32_t counts_per_rev;
  double T;
  bool velocity_mode;

  uint32_t encode_angle(double deg) const {
    const double c = std::floor(deg / 360.0 * double(counts_per_rev));
    return uint32_t(int64_t(c));  // two's complement wrap, as a hardware counter does
  }
  hal::EncoderCodecConfig codec_config() const {
    hal::EncoderCodecConfig k;
    k.counts_per_rev = counts_per_rev;
    k.unit = hal::AngleUnit::degrees;
    k.mode = velocity_mode ? hal::EncoderMode::velocity : hal::EncoderMode::angle;
    k.T = T;
    return k;
  }
};

}  // namespace qsmf::sim
