// Sensor codecs: encoder counts across the 32-bit wrap, both modes, units, fixed point;
// ultrasonic speed of sound, distance = c*t/2 and the three no-echo modes.
#include <gtest/gtest.h>

#include <cmath>

#include "qsmf/hal/encoder_codec.hpp"
#include "qsmf/hal/ultrasonic_codec.hpp"

namespace {
using namespace qsmf::hal;

TEST(CountDelta, SignedDifferenceOfUnsignedCounts) {
  EXPECT_EQ(count_delta(0u, 0xFFFFFFFFu), 1);
  EXPECT_EQ(count_delta(0xFFFFFFFFu, 0u), -1);
  EXPECT_EQ(count_delta(2u, 0xFFFFFFFEu), 4);
  EXPECT_EQ(count_delta(0x80000000u, 0x7FFFFFFFu), 1);
  EXPECT_EQ(count_delta(0x7FFFFFFFu, 0x80000000u), -1);
  EXPECT_EQ(count_delta(0x7FFFFFFFu, 0u), 0x7FFFFFFF);
  EXPECT_EQ(count_delta(0x80000000u, 0u), int32_t(-0x7FFFFFFF - 1));
}

EncoderCodecConfig cfg(EncoderMode mode, AngleUnit unit = AngleUnit::degrees) {
  EncoderCodecConfig c;
  c.counts_per_rev = 4000;  // 0.09 deg per count
  c.mode = mode;
  c.unit = unit;
  c.T = 0.001;
  return c;
}

TEST(EncoderCodec, AngleAcrossWrapIsContinuous) {
  EncoderCodec<double> k{cfg(EncoderMode::angle)};
  ASSERT_EQ(k.status(), CodecStatus::ok);
  // Start 5 counts below the wrap, step +3 counts per frame through 0xFFFFFFFF -> 0.
  uint32_t count = 0xFFFFFFFBu;
  auto s = k.update({count, 0, 0}, 0);
  ASSERT_EQ(s.kind, SampleKind::sample);
  EXPECT_DOUBLE_EQ(s.value, -5 * 0.09);  // the first count read as signed: -5
  for (int i = 1; i <= 6; ++i) {
    count += 3u;
    s = k.update({count, 0, uint8_t(i)}, 0);
    EXPECT_NEAR(s.value, (-5 + 3 * i) * 0.09, 1e-12) << "frame " << i << " count " << count;
  }
  EXPECT_EQ(k.position_counts(), 13);
}

TEST(EncoderCodec, VelocityModeDifferenceAcrossWrap) {
  EncoderCodec<double> k{cfg(EncoderMode::velocity)};
  auto s = k.update({0xFFFFFFFEu, 0, 0}, 0);
  EXPECT_EQ(s.kind, SampleKind::none) << "the first frame only primes the difference";
  s = k.update({0x00000003u, 0, 1}, 0);  // +5 counts in 1 ms
  ASSERT_EQ(s.kind, SampleKind::sample);
  EXPECT_NEAR(s.value, 5 * 0.09 / 0.001, 1e-9);  // 450 deg/s
  s = k.update({0xFFFFFFFFu, 0, 2}, 0);          // -4 counts back across the wrap
  EXPECT_NEAR(s.value, -4 * 0.09 / 0.001, 1e-9);
  // Two frames lost: the 9 counts took 3 periods.
  s = k.update({0x00000008u, 0, 5}, 2);
  EXPECT_EQ(s.periods, 3u);
  EXPECT_NEAR(s.value, 9 * 0.09 / 0.003, 1e-9);
}

TEST(EncoderCodec, LongRunAcrossManyWrapsKeepsPosition) {
  // 3 * 2^32 + 12345 counts in steps of 2^20: the 64-bit position follows every wrap.
  EncoderCodec<double> k{cfg(EncoderMode::angle)};
  uint32_t count = 0;
  k.update({count, 0, 0}, 0);
  const int steps = 3 * 4096;
  for (int i = 0; i < steps; ++i) {
    count += 1u << 20;
    k.update({count, 0, uint8_t(i + 1)}, 0);
  }
  EXPECT_EQ(k.position_counts(), int64_t(3) << 32);
}

TEST(EncoderCodec, RadiansAndSensorTimestamps) {
  EncoderCodecConfig c = cfg(EncoderMode::velocity, AngleUnit::radians);
  c.time = TimeSource::sensor;
  EncoderCodec<float> k{c};
  ASSERT_EQ(k.status(), CodecStatus::ok);
  k.update({100, 65000, 0}, 0);
  // Timestamp wraps 65000 -> 464: dt = 1000 us; +40 counts = 0.01 rev = 0.0628 rad in 1 ms.
  auto s = k.update({140, 464, 1}, 0);
  ASSERT_EQ(s.kind, SampleKind::sample);
  EXPECT_EQ(s.dt_us, 1000u);
  EXPECT_NEAR(s.value, 0.01 * 2 * M_PI / 0.001, 1e-3);
  // A repeated timestamp (dt = 0) cannot give a velocity: hold.
  s = k.update({150, 464, 2}, 0);
  EXPECT_EQ(s.kind, SampleKind::hold);
}

TEST(EncoderCodec, ReceiveTimestamps) {
  EncoderCodecConfig c = cfg(EncoderMode::velocity);
  c.time = TimeSource::receive;
  EncoderCodec<double> k{c};
  ASSERT_EQ(k.status(), CodecStatus::ok);
  k.update({0, 0, 0}, 0, 1'000'000'000'000ull);
  auto s = k.update({20, 0, 1}, 0, 1'000'000'002'000ull);  // 20 counts in 2 ms
  EXPECT_EQ(s.dt_us, 2000u);
  EXPECT_NEAR(s.value, 20 * 0.09 / 0.002, 1e-9);
  s = k.update({30, 0, 2}, 0, 1'000'000'001'000ull);  // time went backwards (a replayed log)
  EXPECT_EQ(s.kind, SampleKind::hold);
  EXPECT_EQ(k.position_counts(), 30) << "the position still follows the counts";
}

TEST(EncoderCodec, FixedPointMatchesDoubleWithinOneLsb) {
  EncoderCodec<qsmf::q16_16> kq{cfg(EncoderMode::velocity)};
  EncoderCodec<double> kd{cfg(EncoderMode::velocity)};
  ASSERT_EQ(kq.status(), CodecStatus::ok);
  uint32_t count = 0xFFFFF000u;
  kq.update({count, 0, 0}, 0);
  kd.update({count, 0, 0}, 0);
  const int32_t steps[] = {1, -1, 7, 100, -250, 3, 0, 333};
  for (int i = 0; i < 8; ++i) {
    count += uint32_t(steps[i]);
    const auto q = kq.update({count, 0, uint8_t(i + 1)}, 0);
    const auto d = kd.update({count, 0, uint8_t(i + 1)}, 0);
    EXPECT_FALSE(q.saturated);
    EXPECT_NEAR(q.value.to_double(), d.value, 1.0 / 65536) << "step " << steps[i];
  }
  // 400 counts per ms = 36000 deg/s: beyond q16_16's +-32768, saturates and says so.
  count += 400u;
  const auto q = kq.update({count, 0, 9}, 0);
  EXPECT_TRUE(q.saturated);
  EXPECT_EQ(q.value.raw, qsmf::q16_16::raw_max);
}

TEST(EncoderCodec, SetupErrors) {
  EncoderCodecConfig c = cfg(EncoderMode::angle);
  c.counts_per_rev = 0;
  EXPECT_EQ(EncoderCodec<float>{c}.status(), CodecStatus::bad_counts_per_rev);
  c = cfg(EncoderMode::angle);
  c.T = 0;
  EXPECT_EQ(EncoderCodec<float>{c}.status(), CodecStatus::bad_period);
  c.T = std::nan("");
  EXPECT_EQ(EncoderCodec<float>{c}.status(), CodecStatus::bad_period);
  c = cfg(EncoderMode::angle);
  c.time = TimeSource::sensor;
  EXPECT_EQ(EncoderCodec<qsmf::q16_16>{c}.status(), CodecStatus::bad_time_source);
  EXPECT_EQ(EncoderCodec<double>{c}.status(), CodecStatus::ok);
}

TEST(SpeedOfSound, Formula) {
  EXPECT_DOUBLE_EQ(speed_of_sound(0), 331.3);
  EXPECT_NEAR(speed_of_sound(20), 343.42, 1e-12);
  EXPECT_NEAR(speed_of_sound(-40), 307.06, 1e-12);
}

UltrasonicCodecConfig ucfg(NoEcho mode, double theta = 20.0) {
  UltrasonicCodecConfig c;
  c.temperature_c = theta;
  c.max_range_cm = 80.0;
  c.no_echo = mode;
  c.T = 0.01;
  return c;
}

TEST(UltrasonicCodec, DistanceIsHalfTheRoundTrip) {
  UltrasonicCodec<double> k{ucfg(NoEcho::max_range)};
  ASSERT_EQ(k.status(), CodecStatus::ok);
  // 56 cm (the paper's chair) at 20 degC: t = 2 * 0.56 / 343.42 = 3261.3 us.
  const auto s = k.update({3261, 0, 0}, 0);
  ASSERT_EQ(s.kind, SampleKind::sample);
  EXPECT_NEAR(s.value, 343.42 * 3261e-6 / 2 * 100, 1e-9);
  EXPECT_NEAR(s.value, 56.0, 0.01);
}

TEST(UltrasonicCodec, TemperatureChangesDistance) {
  UltrasonicCodec<double> k{ucfg(NoEcho::max_range, 0.0)};
  EXPECT_NEAR(k.update({10000, 0, 0}, 0).value, 331.3 * 0.01 / 2 * 100, 1e-9);  // 165.65 cm
  ASSERT_EQ(k.set_temperature(30.0), CodecStatus::ok);
  EXPECT_NEAR(k.update({10000, 0, 1}, 0).value, (331.3 + 18.18) * 0.01 / 2 * 100, 1e-9);
  EXPECT_EQ(k.set_temperature(-1000.0), CodecStatus::bad_temperature);
  EXPECT_NEAR(k.update({10000, 0, 2}, 0).value, (331.3 + 18.18) * 0.01 / 2 * 100, 1e-9)
      << "a refused temperature keeps the previous one";
}

TEST(UltrasonicCodec, NoEchoModes) {
  UltrasonicCodec<float> zero{ucfg(NoEcho::zero)};
  UltrasonicCodec<float> max{ucfg(NoEcho::max_range)};
  UltrasonicCodec<float> hold{ucfg(NoEcho::no_sample)};
  const UltrasonicMsg none{no_echo, 0, 0};
  auto s = zero.update(none, 0);
  EXPECT_EQ(s.kind, SampleKind::sample);
  EXPECT_EQ(s.value, 0.0f);
  s = max.update(none, 0);
  EXPECT_EQ(s.kind, SampleKind::sample);
  EXPECT_EQ(s.value, 80.0f);
  s = hold.update(none, 0);
  EXPECT_EQ(s.kind, SampleKind::hold);
}

TEST(UltrasonicCodec, FixedPointDistance) {
  UltrasonicCodec<qsmf::q16_16> kq{ucfg(NoEcho::max_range)};
  ASSERT_EQ(kq.status(), CodecStatus::ok);
  for (int ti : {0, 1, 3261, 4659, 60000}) {
    const uint16_t t = uint16_t(ti);
    const auto s = kq.update({t, 0, 0}, 0);
    EXPECT_NEAR(s.value.to_double(), 343.42 * t * 5e-5, 1.0 / 65536) << t;
  }
  const auto m = kq.update({no_echo, 0, 0}, 0);
  EXPECT_EQ(m.value.raw, 80 << 16);
}

TEST(UltrasonicCodec, SensorTimestampsWrap) {
  UltrasonicCodecConfig c = ucfg(NoEcho::zero);
  c.time = TimeSource::sensor;
  UltrasonicCodec<float> k{c};
  EXPECT_EQ(k.update({1000, 60000, 0}, 0).dt_us, 0u);
  EXPECT_EQ(k.update({1000, 4464, 1}, 0).dt_us, 10000u);  // 60000 -> 70000 mod 65536
  EXPECT_EQ(k.update({1000, 4464, 2}, 0).kind, SampleKind::hold);
  c.time = TimeSource::receive;
  EXPECT_EQ(UltrasonicCodec<qsmf::q16_16>{c}.status(), CodecStatus::bad_time_source);
}

TEST(UltrasonicCodec, SetupErrors) {
  UltrasonicCodecConfig c = ucfg(NoEcho::zero);
  c.max_range_cm = 0;
  EXPECT_EQ(UltrasonicCodec<float>{c}.status(), CodecStatus::bad_max_range);
  c = ucfg(NoEcho::zero, -600.0);
  EXPECT_EQ(UltrasonicCodec<float>{c}.status(), CodecStatus::bad_temperature);
  c = ucfg(NoEcho::zero);
  c.max_range_cm = 40000.0;  // beyond q16_16
  EXPECT_EQ(UltrasonicCodec<qsmf::q16_16>{c}.status(), CodecStatus::bad_range);
}

}  // namespace
