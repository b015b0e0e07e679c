// Channel: decoder + codec + filter + output encoder glued together. Checked against the same
// pipeline composed by hand from the core filter, and for its status bits and counters.
#include <gtest/gtest.h>

#include <cmath>

#include "qsmf/filter.hpp"
#include "qsmf/gated_stage.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/velocity_stage.hpp"

namespace {
using namespace qsmf::hal;

using EncF = Channel<EncoderCodec<float>>;
using EncD = Channel<EncoderCodec<double>>;
using UsD = Channel<UltrasonicCodec<double>>;
using UsQ = Channel<UltrasonicCodec<qsmf::q16_16>>;

EncF::Config angle_cfg() {
  EncF::Config c;
  c.codec.counts_per_rev = 4000;
  c.codec.mode = EncoderMode::angle;
  c.codec.T = 0.001;
  c.params = {2000.0, 4.0, 0.001};
  return c;
}

OutputMsg read_out(const CanFrame& f, FrameId id) {
  OutputMsg m;
  EXPECT_EQ(parse(f, id, m), Reject::none);
  return m;
}

TEST(Channel, MatchesHandComposedPipeline) {
  EncF ch{angle_cfg()};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  EXPECT_EQ(ch.output_id(), default_encoder_angle_out_id);
  qsmf::Filter<float> ref{qsmf::Params<float>{2000.0f, 4.0f, 0.001f}};
  OutputDecoder od{default_encoder_angle_out_id};
  for (int k = 0; k < 500; ++k) {
    const uint32_t count = uint32_t(int32_t(400.0 * std::sin(0.01 * k)) + (k % 13 == 0 ? 90 : 0));
    CanFrame in = encode(default_encoder_id, EncoderMsg{count, 0, uint8_t(k)});
    CanFrame out;
    const ChannelEvent ev = ch.on_frame(in, out);
    ASSERT_TRUE(ev.published);
    const float u = float(qsmf::hal::count_delta(count, 0)) * float(360.0 / 4000.0);
    if (k == 0)
      ref.reset(u);
    else
      ref.step(u);
    const auto d = od.decode(out);
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.lost, 0u);
    EXPECT_EQ(d.msg.status, 0);
    // Within half a wire LSB of the filter's value, plus float rounding of the product v * 1/LSB.
    const double v = double(ref.value()) / 0.001, dv = double(ref.derivative()) / 0.01;
    EXPECT_NEAR(d.msg.value, v, 0.5 + 1e-6 * std::fabs(v)) << k;
    EXPECT_NEAR(d.msg.derivative, dv, 0.5 + 1e-6 * std::fabs(dv)) << k;
  }
  EXPECT_EQ(ch.counters().frames_out, 500u);
}

// velocity_ratio > 0 (the node's velocity = stage): the published derivative is the velocity
// stage's, bit for bit qsmf::VelocityStage<float> on the same samples (a lost frame: both step
// over the two periods), the value still qsmf's; fixed point refuses it.
TEST(Channel, VelocityStagePublishesTheStagesVelocity) {
  EncF::Config cfg = angle_cfg();
  cfg.velocity_ratio = 3e4;
  EncF ch{cfg};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  qsmf::VelocityStage<float> ref{{{2000.0f, 4.0f, 0.001f}, 3e4f}};
  qsmf::Filter<float> plain{qsmf::Params<float>{2000.0f, 4.0f, 0.001f}};
  OutputDecoder od{default_encoder_angle_out_id};
  bool differs = false;
  for (int k = 0; k < 400; ++k) {
    if (k == 200) continue;  // a lost frame
    const uint32_t count = uint32_t(int32_t(400.0 * std::sin(0.01 * k)) + (k % 13 == 0 ? 90 : 0));
    CanFrame out;
    ASSERT_TRUE(
        ch.on_frame(encode(default_encoder_id, EncoderMsg{count, 0, uint8_t(k)}), out).published);
    const float u = float(qsmf::hal::count_delta(count, 0)) * float(360.0 / 4000.0);
    if (k == 0) {
      ref.reset(u);
      plain.reset(u);
    } else if (k == 201) {
      ref.step(u, 2.0f * 0.001f);
      plain.step(u, 2.0f * 0.001f);
    } else {
      ref.step(u);
      plain.step(u);
    }
    ASSERT_EQ(ch.value(), double(ref.value())) << k;
    ASSERT_EQ(ch.derivative(), double(ref.derivative())) << k;
    differs = differs || ref.derivative() != plain.derivative();
    const auto d = od.decode(out);
    ASSERT_TRUE(d.ok());
    const double dv = double(ref.derivative()) / 0.01;
    EXPECT_NEAR(d.msg.derivative, dv, 0.5 + 1e-6 * std::fabs(dv)) << k;
  }
  EXPECT_TRUE(differs);  // the stage's velocity is not qsmf's x2
  UsQ::Config q;
  q.params = {200.0, 4.0, 0.01};
  q.velocity_ratio = 3e4;
  EXPECT_FALSE(UsQ{q}.ok());
}

// velocity_ratio and velocity_gate > 0 (the node's velocity = gated): the published derivative is
// the gated stage's, bit for bit qsmf::GatedStage<float> on the same samples: over the nominal T
// with a lost frame (both step over the two periods), and over the sensor's time stamps (both step
// over the frame's dt); the impulses lie outside the gate (coasted by both). Fixed point, and a
// gate that is not > 0, are refused.
void expect_gated_channel(bool sensor_time) {
  EncF::Config cfg = angle_cfg();
  cfg.velocity_ratio = 3e4;
  cfg.velocity_gate = 2.0;  // deg; the impulses are 8.1
  if (sensor_time) cfg.codec.time = TimeSource::sensor;
  EncF ch{cfg};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  qsmf::GatedStage<float> ref{{{2000.0f, 4.0f, 0.001f}, 3e4f, 2.0f}};
  qsmf::VelocityStage<float> stage{{{2000.0f, 4.0f, 0.001f}, 3e4f}};
  OutputDecoder od{default_encoder_angle_out_id};
  bool differs = false;
  uint16_t t_us = 0;
  for (int k = 0; k < 400; ++k) {
    const uint16_t dt_us = uint16_t(k % 5 == 2 ? 1300 : k % 5 == 4 ? 700 : 1000);
    t_us = uint16_t(t_us + dt_us);
    if (k == 200) continue;  // a lost frame
    const uint32_t count = uint32_t(int32_t(400.0 * std::sin(0.01 * k)) + (k % 13 == 0 ? 90 : 0));
    CanFrame out;
    ASSERT_TRUE(ch.on_frame(encode(default_encoder_id, EncoderMsg{count, t_us, uint8_t(k)}), out)
                    .published);
    const float u = float(qsmf::hal::count_delta(count, 0)) * float(360.0 / 4000.0);
    if (k == 0) {
      ref.reset(u);
      stage.reset(u);
    } else if (sensor_time) {
      const uint16_t dt = k == 201 ? uint16_t(dt_us + 1000) : dt_us;  // frame 200's dt is 1000
      ref.step(u, float(dt) * float(1e-6));
      stage.step(u, float(dt) * float(1e-6));
    } else if (k == 201) {
      ref.step(u, 2.0f * 0.001f);
      stage.step(u, 2.0f * 0.001f);
    } else {
      ref.step(u);
      stage.step(u);
    }
    ASSERT_EQ(ch.value(), double(ref.value())) << k;
    ASSERT_EQ(ch.derivative(), double(ref.derivative())) << k;
    differs = differs || ref.derivative() != stage.derivative();
    const auto d = od.decode(out);
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.msg.status & out_status::saturated, 0);
    const double dv = double(ref.derivative()) / 0.01;
    EXPECT_NEAR(d.msg.derivative, dv, 0.5 + 1e-6 * std::fabs(dv)) << k;
  }
  EXPECT_TRUE(differs);  // not the velocity stage's
  EXPECT_GE(ref.coasted(), 30u);
  EXPECT_EQ(ch.velocity_coasted(), ref.coasted());
  EXPECT_EQ(ch.counters().filter_rejected, 0u);
}

TEST(Channel, GatedStagePublishesTheGatedStagesVelocity) {
  expect_gated_channel(false);
  expect_gated_channel(true);
  UsQ::Config q;
  q.params = {200.0, 4.0, 0.01};
  q.velocity_ratio = 3e4;
  q.velocity_gate = 1.0;
  EXPECT_FALSE(UsQ{q}.ok());
  for (const double gate : {-1.0, std::nan("")}) {
    EncF::Config c = angle_cfg();
    c.velocity_ratio = 3e4;
    c.velocity_gate = gate;
    EXPECT_STREQ(EncF{c}.setup_error(), qsmf::to_string(qsmf::Status::bad_param)) << gate;
  }
}

TEST(Channel, StartsAtFirstSample) {
  EncF ch{angle_cfg()};
  CanFrame out;
  ch.on_frame(encode(default_encoder_id, EncoderMsg{1000, 0, 0}), out);  // 90 deg
  const OutputMsg m = read_out(out, default_encoder_angle_out_id);
  EXPECT_EQ(m.value, 90000);
  EXPECT_EQ(m.derivative, 0);
  auto c = angle_cfg();
  c.start_at_first_sample = false;  // the paper's start at rest at 0
  EncF ch0{c};
  ch0.on_frame(encode(default_encoder_id, EncoderMsg{1000, 0, 0}), out);
  EXPECT_LT(read_out(out, default_encoder_angle_out_id).value, 90000);
}

TEST(Channel, RejectedFramePublishesNothingAndFlagsTheNextOutput) {
  EncF ch{angle_cfg()};
  qsmf::Filter<float> ref{qsmf::Params<float>{2000.0f, 4.0f, 0.001f}};
  CanFrame out;
  ch.on_frame(encode(default_encoder_id, EncoderMsg{0, 0, 0}), out);
  ref.reset(0.0f);
  CanFrame bad = encode(default_encoder_id, EncoderMsg{40000, 0, 1});
  bad.data[2] ^= 0x01;  // CRC mismatch: an impulse that must not reach the filter
  const ChannelEvent ev = ch.on_frame(bad, out);
  EXPECT_EQ(ev.reject, Reject::bad_crc);
  EXPECT_FALSE(ev.published);
  ch.on_frame(encode(default_encoder_id, EncoderMsg{10, 0, 1}), out);
  ref.step(10 * 0.09f);
  const OutputMsg m = read_out(out, default_encoder_angle_out_id);
  EXPECT_EQ(m.status, out_status::rejected);
  EXPECT_EQ(m.value, int32_t(std::lround(double(ref.value()) / 0.001)));
  ch.on_frame(encode(default_encoder_id, EncoderMsg{20, 0, 2}), out);
  EXPECT_EQ(read_out(out, default_encoder_angle_out_id).status, 0)
      << "the flag is cleared once reported";
  EXPECT_EQ(ch.counters().decode.rejected_by(Reject::bad_crc), 1u);
}

TEST(Channel, LostFramesFlaggedAndVelocitySpansTheGap) {
  EncD::Config c;
  c.codec.counts_per_rev = 4000;
  c.codec.mode = EncoderMode::velocity;
  c.params = {1e5, 4.0, 0.001};
  EncD ch{c};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  qsmf::Filter<double> ref{qsmf::Params<double>{1e5, 4.0, 0.001}};
  CanFrame out;
  EXPECT_FALSE(ch.on_frame(encode(default_encoder_id, EncoderMsg{0, 0, 0}), out).published);
  ch.on_frame(encode(default_encoder_id, EncoderMsg{10, 0, 1}), out);  // 900 deg/s
  ref.reset(900.0);
  const ChannelEvent ev = ch.on_frame(encode(default_encoder_id, EncoderMsg{40, 0, 4}), out);
  EXPECT_EQ(ev.lost, 2u);
  ref.step(30 * 0.09 / 0.003, 0.003);  // 30 counts over 3 periods, stepped over 3 ms
  const OutputMsg m = read_out(out, default_encoder_velocity_out_id);
  EXPECT_EQ(m.status, out_status::lost);
  EXPECT_EQ(m.value, int32_t(std::lround(ref.value() / 0.01)));
  EXPECT_EQ(m.derivative, int32_t(std::lround(ref.derivative() / 0.1)));
  EXPECT_EQ(ch.counters().decode.lost, 2u);
}

TEST(Channel, ReceiveTimeStepsOverTheMeasuredInterval) {
  UsD::Config c;
  c.codec.time = TimeSource::receive;
  c.params = {500.0, 4.0, 0.01};
  UsD ch{c};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  qsmf::Filter<double> ref{qsmf::Params<double>{500.0, 4.0, 0.01}};
  CanFrame out;
  uint64_t t = 5'000'000;
  const uint32_t gaps[] = {10000, 12000, 8000, 30000, 10000};
  ch.on_frame(encode(default_ultrasonic_id, UltrasonicMsg{3000, 0, 0}), t, out);
  ref.reset(343.42 * 3000 * 5e-5);
  for (uint8_t i = 0; i < 5; ++i) {
    t += gaps[i];
    const uint16_t echo = uint16_t(3000 + 100 * i);
    ch.on_frame(encode(default_ultrasonic_id, UltrasonicMsg{echo, 0, uint8_t(i + 1)}), t, out);
    ref.step(343.42 * echo * 5e-5, gaps[i] * 1e-6);
    EXPECT_NEAR(ch.value(), ref.value(), 1e-9) << int(i);
    EXPECT_NEAR(ch.derivative(), ref.derivative(), 1e-6) << int(i);
  }
}

TEST(Channel, StaleRepeatsTheHeldState) {
  EncF ch{angle_cfg()};
  CanFrame a, b;
  ch.on_frame(encode(default_encoder_id, EncoderMsg{500, 0, 0}), a);
  ch.stale(b);
  const OutputMsg ma = read_out(a, default_encoder_angle_out_id);
  const OutputMsg mb = read_out(b, default_encoder_angle_out_id);
  EXPECT_EQ(mb.status, out_status::stale);
  EXPECT_EQ(mb.value, ma.value);
  EXPECT_EQ(mb.alive, (ma.alive + 1) & 0xF);
  EXPECT_EQ(ch.counters().stale, 1u);
}

TEST(Channel, NoEchoAsNoSampleHolds) {
  UsD::Config c;
  c.codec.no_echo = NoEcho::no_sample;
  c.params = {500.0, 4.0, 0.01};
  UsD ch{c};
  ASSERT_TRUE(ch.ok()) << ch.setup_error();
  CanFrame out;
  ch.on_frame(encode(default_ultrasonic_id, UltrasonicMsg{3261, 0, 0}), out);
  ch.on_frame(encode(default_ultrasonic_id, UltrasonicMsg{3300, 0, 1}), out);
  const OutputMsg before = read_out(out, default_ultrasonic_out_id);
  const ChannelEvent ev =
      ch.on_frame(encode(default_ultrasonic_id, UltrasonicMsg{no_echo, 0, 2}), out);
  EXPECT_TRUE(ev.published);
  EXPECT_TRUE(ev.filter_rejected);
  const OutputMsg held = read_out(out, default_ultrasonic_out_id);
  EXPECT_EQ(held.status, out_status::rejected);
  EXPECT_EQ(held.value, before.value);
  EXPECT_EQ(held.derivative, before.derivative);
  EXPECT_EQ(ch.counters().filter_rejected, 1u);
}

TEST(Channel, MaxRangeImpulseIsFilteredNotPassed) {
  // The paper's second motion: no echo recorded as 80 cm. One impulse barely moves the output.
  UsD::Config c;
  c.codec.no_echo = NoEcho::max_range;
  c.params = {500.0, 4.0, 0.01};
  UsD ch{c};
  CanFrame out;
  uint8_t a = 0;
  for (int k = 0; k < 50; ++k)
    ch.on_frame(encode(default_ultrasonic_id, UltrasonicMsg{3261, 0, a++}), out);
  ch.on_frame(encode(default_ultrasonic_id, UltrasonicMsg{no_echo, 0, a++}), out);
  const OutputMsg m = read_out(out, default_ultrasonic_out_id);
  const double d = m.value * 0.001;
  EXPECT_NEAR(d, 56.0, 0.1) << "one 80 cm impulse moves the output by at most F*T^2*alpha";
}

TEST(Channel, FixedPointUltrasonicTracksDouble) {
  UsQ::Config cq;
  cq.params = {500.0, 4.0, 0.01};
  UsD::Config cd;
  cd.params = cq.params;
  UsQ q{cq};
  UsD d{cd};
  ASSERT_TRUE(q.ok()) << q.setup_error();
  CanFrame oq, od;
  for (int k = 0; k < 300; ++k) {
    const uint16_t t = uint16_t(3000 + 300 * std::sin(0.05 * k));
    const CanFrame in =
        encode(default_ultrasonic_id, UltrasonicMsg{k % 17 == 5 ? no_echo : t, 0, uint8_t(k)});
    q.on_frame(in, oq);
    d.on_frame(in, od);
    const OutputMsg mq = read_out(oq, default_ultrasonic_out_id);
    const OutputMsg md = read_out(od, default_ultrasonic_out_id);
    EXPECT_NEAR(mq.value, md.value, 2) << k;              // 0.002 cm
    EXPECT_NEAR(mq.derivative, md.derivative, 200) << k;  // 0.2 cm/s: x2 = v/T amplifies 1 LSB
  }
}

TEST(Channel, Int24ClipSetsSaturated) {
  auto c = angle_cfg();
  EncF ch{c};
  CanFrame out;
  ch.on_frame(encode(default_encoder_id, EncoderMsg{100000, 0, 0}), out);  // 9000 deg > 8388.607
  const OutputMsg m = read_out(out, default_encoder_angle_out_id);
  EXPECT_EQ(m.value, i24_max);
  EXPECT_EQ(m.status, out_status::saturated);
  EXPECT_EQ(ch.counters().saturated, 1u);
}

TEST(Channel, RadiansGoOutInDegrees) {
  EncD::Config c;
  c.codec.counts_per_rev = 4000;
  c.codec.mode = EncoderMode::angle;
  c.codec.unit = AngleUnit::radians;
  c.params = {2000.0, 4.0, 0.001};
  EncD ch{c};
  CanFrame out;
  ch.on_frame(encode(default_encoder_id, EncoderMsg{1000, 0, 0}), out);
  EXPECT_NEAR(ch.value(), M_PI / 2, 1e-12);
  EXPECT_EQ(read_out(out, default_encoder_angle_out_id).value, 90000);
}

TEST(Channel, SetupErrorsNameTheProblem) {
  auto c = angle_cfg();
  c.params.F = -1;
  EncF bad{c};
  EXPECT_FALSE(bad.ok());
  EXPECT_STREQ(bad.setup_error(), qsmf::to_string(qsmf::Status::bad_F));
  c = angle_cfg();
  c.codec.counts_per_rev = 0;
  EXPECT_STREQ(EncF{c}.setup_error(), to_string(CodecStatus::bad_counts_per_rev));
  c = angle_cfg();
  c.out = FrameId{0x800, false};
  EXPECT_FALSE(EncF{c}.ok());
  UsQ::Config q;
  q.codec.time = TimeSource::sensor;
  EXPECT_STREQ(UsQ{q}.setup_error(), to_string(CodecStatus::bad_time_source));
}

TEST(Channel, UsableThroughTheInterface) {
  EncF e{angle_cfg()};
  UsQ::Config uc;
  uc.params = {500.0, 4.0, 0.01};
  UsQ u{uc};
  ChannelInterface* chans[] = {&e, &u};
  const CanFrame frames[] = {encode(default_encoder_id, EncoderMsg{10, 0, 0}),
                             encode(default_ultrasonic_id, UltrasonicMsg{3000, 0, 0})};
  int published = 0;
  for (const CanFrame& f : frames)
    for (ChannelInterface* ch : chans)
      if (ch->input_id() == FrameId{f.id, f.extended}) {
        CanFrame out;
        published += ch->on_frame(f, out).published;
      }
  EXPECT_EQ(published, 2);
  EXPECT_EQ(chans[1]->output_kind(), OutputKind::ultrasonic);
  EXPECT_NEAR(u.value(), 343.42 * 3000 * 5e-5, 1.0 / 65536);
}

}  // namespace
