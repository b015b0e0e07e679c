// ChannelSamples (boards/linux/src/channel_samples.hpp) yields exactly the samples the node's own
// hal::Channel steps its filter with: a qsmf::Filter<double> fed ChannelSamples' output as
// hal::Channel steps it (reset at the first sample, nothing on a hold, the lost periods as one
// longer step) stays bit-identical to the Channel built from the same [channel] section, frame
// by frame, through bad CRCs, repeated and skipped alive counters, out-of-range echoes, missing
// echoes and a counter wrap.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "channel_config.hpp"
#include "channel_samples.hpp"
#include "config.hpp"
#include "qsmf/filter.hpp"
#include "qsmf/hal/dbc_channel.hpp"
#include "qsmf/hal/encode.hpp"

namespace {

using namespace qsmf;

node::ChannelConfig section(const std::string& text) {
  node::NodeConfig cfg;
  std::string error;
  EXPECT_TRUE(node::parse_config(text, "test.conf", cfg, error)) << error;
  return cfg.channels.at(0);
}

// Steps f with a sample as hal::Channel::step does, after the reset at the first one.
void step_like_channel(Filter<double>& f, bool& started, const node::DecodedSample& s, double T) {
  if (s.kind != hal::SampleKind::sample) return;
  if (!started) {
    f.reset(s.value);
    started = true;
  } else if (s.dt_us != 0) {
    f.step(s.value, double(s.dt_us) * 1e-6);
  } else if (s.periods > 1) {
    f.step(s.value, double(s.periods) * T);
  } else {
    f.step(s.value);
  }
}

template <class Ch, class Msg, class Make>
void check(const node::ChannelConfig& c, const typename Ch::Config& k, size_t n, Make make_msg) {
  Ch ch{k};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  std::string error;
  const auto src = node::ChannelSamples::create(c, error);
  ASSERT_NE(src, nullptr) << error;
  Filter<double> f{{c.F, c.alpha, c.T}};
  bool started = false;
  size_t samples = 0, rejects = 0;
  for (size_t i = 0; i < n; ++i) {
    hal::CanFrame in = hal::encode(c.input, make_msg(i));
    if (i % 37 == 5) in.data[1] ^= 0x10;  // a corrupted payload: bad CRC
    hal::CanFrame out;
    const hal::ChannelEvent ev = ch.on_frame(in, 0, out);
    const node::DecodedSample s = src->on_frame(in, 0);
    ASSERT_EQ(int(s.reject), int(ev.reject)) << "frame " << i;
    ASSERT_EQ(int(s.kind), int(ev.kind)) << "frame " << i;
    rejects += s.reject != hal::Reject::none;
    samples += s.kind == hal::SampleKind::sample;
    step_like_channel(f, started, s, c.T);
    const double a = ch.value(), b = f.value();
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "frame " << i << ": " << a << " vs " << b;
  }
  EXPECT_GT(samples, n / 2);
  EXPECT_GT(rejects, n / 40);
}

TEST(ChannelSamples, UltrasonicIsWhatTheChannelFilters) {
  for (const char* no_echo : {"zero", "max-range", "no-sample"}) {
    const node::ChannelConfig c =
        section(std::string("[channel r]\nsensor = ultrasonic\ninput_id = 0x110\n"
                            "F = 50\nalpha = 2\nT = 0.01\npolicy = double\n"
                            "max_echo_us = 6000\nno_echo = ") +
                no_echo + "\n");
    check<hal::Channel<hal::UltrasonicCodec<double>>, hal::UltrasonicMsg>(
        c, node::ultrasonic_config<double>(c), 3000, [](size_t i) {
          hal::UltrasonicMsg m;
          m.echo_us =
              i % 23 == 0 ? hal::no_echo : (i % 41 == 0 ? 9000 : uint16_t(2900 + (i * 7919) % 200));
          m.alive = uint8_t(i % 53 == 0 ? i - 1 : (i % 61 == 0 ? i + 2 : i));  // repeated, skipped
          return m;
        });
  }
}

TEST(ChannelSamples, EncoderVelocityAndAngleAreWhatTheChannelFilters) {
  for (const char* mode : {"velocity", "angle"}) {
    const node::ChannelConfig c =
        section(std::string("[channel w]\nsensor = encoder\ninput_id = 0x100\n"
                            "F = 2000\nalpha = 4\nT = 0.001\npolicy = double\n"
                            "counts_per_rev = 4096\nmax_abs_delta = 50\nmode = ") +
                mode + "\n");
    check<hal::Channel<hal::EncoderCodec<double>>, hal::EncoderMsg>(
        c, node::encoder_config<double>(c), 3000, [](size_t i) {
          hal::EncoderMsg m;
          m.count =
              uint32_t(0xFFFFF000u + 3 * i + (i % 29 == 0 ? 500 : 0));  // wraps; jumps out of range
          m.alive = uint8_t(i % 67 == 0 ? i + 3 : i);
          return m;
        });
  }
}

// sensor = dbc (the worked example's WheelSpeeds.LeftSpeed, Motorola order, 4-bit counter):
// ChannelSamples steps a filter to the bits hal::DbcChannel does, through repeated and skipped
// counters and values outside the signal's [-20|20].
TEST(ChannelSamples, DbcSignalIsWhatTheChannelFilters) {
  const node::ChannelConfig c = section(
      std::string("[channel w]\nsensor = dbc\ndbc = ") + QSMF_DIFFDRIVE_DIR +
      "/diffdrive.dbc\nsignal = WheelSpeeds.LeftSpeed\ncounter = Counter\noutput_id = 0x310\n"
      "F = 200\nalpha = 4\nT = 0.01\npolicy = double\n");
  hal::DbcChannel<double> ch{node::dbc_config(c)};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  std::string error;
  const auto src = node::ChannelSamples::create(c, error);
  ASSERT_NE(src, nullptr) << error;
  EXPECT_EQ(src->input_id().id, 0x120u);
  Filter<double> f{{c.F, c.alpha, c.T}};
  bool started = false;
  size_t samples = 0, rejects = 0, lost = 0;
  for (size_t i = 0; i < 3000; ++i) {
    hal::CanFrame in;
    in.id = 0x120;
    in.len = 8;
    const int64_t raw = i % 31 == 0 ? 25000 : int64_t((i * 7919) % 16000) - 8000;  // 25 > 20
    hal::insert_raw(c.dbc.channel.in.value, uint64_t(raw), in.data);
    const size_t counter = i % 53 == 0 ? i - 1 : (i % 61 == 0 ? i + 2 : i);  // repeated, skipped
    hal::insert_raw(c.dbc.channel.in.counter, counter % 16, in.data);
    hal::CanFrame out;
    const hal::ChannelEvent ev = ch.on_frame(in, 0, out);
    const node::DecodedSample s = src->on_frame(in, 0);
    ASSERT_EQ(int(s.reject), int(ev.reject)) << "frame " << i;
    ASSERT_EQ(int(s.kind), int(ev.kind)) << "frame " << i;
    ASSERT_EQ(s.lost, ev.lost) << "frame " << i;
    rejects += s.reject != hal::Reject::none;
    samples += s.kind == hal::SampleKind::sample;
    lost += s.lost;
    step_like_channel(f, started, s, c.T);
    const double a = ch.value(), b = f.value();
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "frame " << i << ": " << a << " vs " << b;
  }
  EXPECT_GT(samples, 2500u);
  EXPECT_GT(rejects, 100u);
  EXPECT_GT(lost, 30u);
}

TEST(ChannelSamples, RefusesWhatTheNodeRefuses) {
  node::ChannelConfig c =
      section("[channel r]\nsensor = ultrasonic\ninput_id = 0x110\nF = 50\nalpha = 2\nT = 0.01\n");
  c.alpha = 0.5;  // past the parser, as a caller could set it
  std::string error;
  EXPECT_EQ(node::ChannelSamples::create(c, error), nullptr);
  EXPECT_NE(error.find("[channel r]: "), std::string::npos) << error;
}

}  // namespace
