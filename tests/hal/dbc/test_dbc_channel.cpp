// DbcChannel<V> (dbc_channel.hpp) and DbcOutput (dbc_output.hpp): the channel wires decoder,
// filter and output as documented. Its outputs are compared with a qsmf::Filter stepped by the
// test on values it decodes itself (raw * factor + offset from the bytes it wrote), and its
// output frames are read back bit by bit through the test's own layout of the qsmf output frame
// (PROTOCOL.md) or the DBC output signals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "qsmf/filter.hpp"
#include "qsmf/hal/crc8.hpp"
#include "qsmf/hal/dbc_channel.hpp"

namespace {

// A little-endian 32-bit field of a frame (each byte widened first: no int promotions).
uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}

using namespace qsmf::hal;

// A wheel speed: Motorola 16-bit signed at 7|16, 0.01 rad/s, range +-300; a 4-bit counter in
// the high nibble of byte 7 (60|4, Intel); multiplexor in byte 6 (48|8), the speed on m1.
DbcSource wheel(bool mux) {
  DbcSource s;
  s.id = {0x321, false};
  s.len = 8;
  s.value.start_bit = 7;
  s.value.length = 16;
  s.value.order = ByteOrder::motorola;
  s.value.is_signed = true;
  s.value.factor = 0.01;
  s.value.min = -300;
  s.value.max = 300;
  s.has_counter = true;
  s.counter.start_bit = 60;
  s.counter.length = 4;
  if (mux) {
    s.value.mux = MuxRole::multiplexed;
    s.value.mux_value = 1;
    s.multiplexor.start_bit = 48;
    s.multiplexor.length = 8;
    s.multiplexor.mux = MuxRole::multiplexor;
  }
  return s;
}

CanFrame wheel_frame(int raw, unsigned counter, unsigned mux = 1) {
  CanFrame f;
  f.id = 0x321;
  f.len = 8;
  f.data[0] = uint8_t((raw >> 8) & 0xFF);
  f.data[1] = uint8_t(raw & 0xFF);
  f.data[6] = uint8_t(mux);
  f.data[7] = uint8_t(counter << 4);
  return f;
}

// qsmf's output frame read back per PROTOCOL.md: int24 LE value, int24 LE derivative, status
// low nibble, alive high nibble, CRC-8 last.
struct Out {
  int32_t value, derivative;
  unsigned status, alive;
};
int32_t i24(const uint8_t* p) {
  const int32_t u = p[0] | (p[1] << 8) | (p[2] << 16);
  return u >= 0x800000 ? u - 0x1000000 : u;
}
Out read_out(const CanFrame& f) {
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(frame_crc8(crc_data_id(f.id, f.extended), f.data, 7), f.data[7]);
  return {i24(f.data), i24(f.data + 3), f.data[6] & 0x0Fu, unsigned(f.data[6] >> 4)};
}

using Ch = DbcChannel<double>;

Ch::Config config(bool mux = false) {
  Ch::Config c;
  c.in = wheel(mux);
  c.params = {50.0, 4.0, 0.01};
  c.out = {0x400, false};
  c.value_lsb = 0.001;
  c.derivative_lsb = 0.01;
  return c;
}

TEST(DbcChannel, FiltersTheDecodedValue) {
  Ch ch(config());
  ASSERT_EQ(ch.setup_error(), nullptr);
  qsmf::Filter<double> ref{qsmf::Params<double>{50.0, 4.0, 0.01}};
  const int raws[] = {1000, 1010, 1025, 5000, 1030, 1040, -200, 1050};
  CanFrame out;
  for (unsigned k = 0; k < 8; ++k) {
    const ChannelEvent ev = ch.on_frame(wheel_frame(raws[k], k), out);
    ASSERT_EQ(ev.reject, Reject::none);
    ASSERT_EQ(ev.kind, SampleKind::sample);
    ASSERT_TRUE(ev.published);
    const double u = raws[k] * 0.01;
    if (k == 0)
      ref.reset(u);
    else
      ref.step(u);
    const Out o = read_out(out);
    EXPECT_EQ(out.id, 0x400u);
    EXPECT_EQ(o.value, std::lround(ref.value() / 0.001)) << k;
    EXPECT_EQ(o.derivative, std::lround(ref.derivative() / 0.01)) << k;
    EXPECT_EQ(o.status, 0u);
    EXPECT_EQ(o.alive, k);
  }
  EXPECT_EQ(ch.value(), ref.value());
  EXPECT_EQ(ch.output_kind(), OutputKind::scaled);
}

TEST(DbcChannel, RejectsLostMuxStale) {
  Ch ch(config(true));
  ASSERT_EQ(ch.setup_error(), nullptr);
  CanFrame out;
  EXPECT_TRUE(ch.on_frame(wheel_frame(1000, 0), out).published);
  // Out of [min|max] (310 rad/s): rejected, nothing published, the next output says so.
  ChannelEvent ev = ch.on_frame(wheel_frame(31000, 1), out);
  EXPECT_EQ(ev.reject, Reject::out_of_range);
  EXPECT_FALSE(ev.published);
  // The multiplexor selects another signal: accepted, no sample, nothing published.
  ev = ch.on_frame(wheel_frame(1000, 2, 5), out);
  EXPECT_EQ(ev.reject, Reject::none);
  EXPECT_EQ(ev.kind, SampleKind::none);
  EXPECT_FALSE(ev.published);
  EXPECT_EQ(ch.not_selected(), 1u);
  // Counter 2 again: a repeat.
  EXPECT_EQ(ch.on_frame(wheel_frame(1000, 2), out).reject, Reject::repeated);
  // Counter 5: 3..4 lost.
  ev = ch.on_frame(wheel_frame(1000, 5), out);
  EXPECT_EQ(ev.lost, 2u);
  ASSERT_TRUE(ev.published);
  Out o = read_out(out);
  EXPECT_EQ(o.status, out_status::rejected | out_status::lost);
  EXPECT_EQ(o.value, 10000);
  ch.stale(out);
  o = read_out(out);
  EXPECT_EQ(o.status, out_status::stale);
  EXPECT_EQ(o.value, 10000);
  EXPECT_EQ(o.alive, 2u);
  const ChannelCounters c = ch.counters();
  EXPECT_EQ(c.decode.accepted, 3u);
  EXPECT_EQ(c.decode.rejected_by(Reject::out_of_range), 1u);
  EXPECT_EQ(c.decode.rejected_by(Reject::repeated), 1u);
  EXPECT_EQ(c.decode.lost, 2u);
  EXPECT_EQ(c.frames_out, 3u);
  EXPECT_EQ(c.stale, 1u);
}

TEST(DbcChannel, NanFloatSignalIsRefused) {
  Ch::Config c = config();
  c.in.value.type = SignalType::float32;
  c.in.value.start_bit = 0;
  c.in.value.length = 32;
  c.in.value.order = ByteOrder::intel;
  c.in.value.factor = 1;
  c.in.has_counter = false;
  Ch ch(c);
  ASSERT_EQ(ch.setup_error(), nullptr);
  CanFrame f;
  f.id = 0x321;
  f.len = 8;
  const uint8_t one[4] = {0x00, 0x00, 0x80, 0x3F}, nan[4] = {0x00, 0x00, 0xC0, 0x7F};
  for (int i = 0; i < 4; ++i) f.data[i] = one[i];
  CanFrame out;
  EXPECT_TRUE(ch.on_frame(f, out).published);
  for (int i = 0; i < 4; ++i) f.data[i] = nan[i];
  const ChannelEvent ev = ch.on_frame(f, out);
  EXPECT_EQ(ev.reject, Reject::out_of_range);
  EXPECT_FALSE(ev.published);
  EXPECT_EQ(ch.value(), 1.0);  // the NaN never reached the filter
}

TEST(DbcChannel, ReceiveTime) {
  Ch::Config c = config();
  c.time = TimeSource::receive;
  Ch ch(c);
  ASSERT_EQ(ch.setup_error(), nullptr);
  qsmf::Filter<double> ref{qsmf::Params<double>{50.0, 4.0, 0.01}};
  CanFrame out;
  ch.on_frame(wheel_frame(1000, 0), 1000000, out);
  ref.reset(10.0);
  ch.on_frame(wheel_frame(1200, 1), 1020000, out);  // 20 ms later
  ref.step(12.0, 0.02);
  EXPECT_EQ(ch.value(), ref.value());
  EXPECT_EQ(ch.derivative(), ref.derivative());
  const ChannelEvent ev = ch.on_frame(wheel_frame(1300, 2), 1020000, out);  // no time passed
  EXPECT_EQ(ev.kind, SampleKind::hold);
  EXPECT_TRUE(ev.published);
  EXPECT_EQ(read_out(out).status, out_status::rejected);
  EXPECT_EQ(ch.value(), ref.value());
}

TEST(DbcChannel, DbcOutputMessage) {
  Ch::Config c = config();
  c.format = DbcOutputFormat::dbc;
  DbcOutput& o = c.dbc_out;
  o.id = {0x1ABCDE00, true};
  o.fd = true;
  o.len = 12;
  o.value.start_bit = 0;  // Intel 32-bit signed, 1e-4 rad/s, [-15|15]
  o.value.length = 32;
  o.value.is_signed = true;
  o.value.factor = 1e-4;
  o.value.min = -15;
  o.value.max = 15;
  o.has_derivative = true;
  o.derivative.type = SignalType::float32;  // Intel float at 32
  o.derivative.start_bit = 32;
  o.derivative.length = 32;
  o.has_status = true;
  o.status.start_bit = 71;  // Motorola 4 bits in byte 8
  o.status.length = 4;
  o.status.order = ByteOrder::motorola;
  o.has_counter = true;
  o.counter.start_bit = 88;
  o.counter.length = 8;
  Ch ch(c);
  ASSERT_EQ(ch.setup_error(), nullptr);
  EXPECT_EQ(ch.output_id(), (FrameId{0x1ABCDE00, true}));
  EXPECT_EQ(ch.output_kind(), OutputKind::dbc_message);
  CanFrame out;
  ch.on_frame(wheel_frame(1000, 0), out);
  ch.on_frame(wheel_frame(1500, 1), out);
  EXPECT_TRUE(out.fd);
  EXPECT_TRUE(out.extended);
  EXPECT_EQ(out.len, 12);
  const int32_t v = int32_t(le32(out.data));
  EXPECT_EQ(v, std::lround(ch.value() / 1e-4));
  float d;
  std::memcpy(&d, out.data + 4, 4);  // little-endian host: the Intel float's bytes as they are
  EXPECT_EQ(d, float(ch.derivative()));
  EXPECT_EQ(out.data[8] >> 4, 0);  // status
  EXPECT_EQ(out.data[11], 1);      // counter: second frame
  // Toward 290 rad/s: beyond the output's [min|max], clamped and marked saturated.
  for (unsigned k = 2; k < 60; ++k) ch.on_frame(wheel_frame(29000, k), out);
  ASSERT_GT(ch.value(), 15.0);
  const int32_t vmax = int32_t(le32(out.data));
  EXPECT_EQ(vmax, 150000);
  EXPECT_EQ(out.data[8] >> 4, out_status::saturated);
  EXPECT_GT(ch.counters().saturated, 0u);
}

TEST(DbcChannel, FixedPoint) {
  DbcChannel<qsmf::q16_16>::Config c;
  c.in = wheel(false);
  c.params = {50.0, 4.0, 0.01};
  c.out = {0x400, false};
  DbcChannel<qsmf::q16_16> ch(c);
  ASSERT_EQ(ch.setup_error(), nullptr);
  CanFrame out;
  ch.on_frame(wheel_frame(1000, 0), out);
  EXPECT_NEAR(ch.value(), 10.0, 1e-4);
  c.time = TimeSource::receive;
  EXPECT_NE(DbcChannel<qsmf::q16_16>(c).setup_error(), nullptr);
}

TEST(DbcChannel, SetupErrors) {
  Ch::Config c = config();
  c.time = TimeSource::sensor;
  EXPECT_NE(Ch(c).setup_error(), nullptr);
  c = config();
  c.value_lsb = 0;
  EXPECT_NE(Ch(c).setup_error(), nullptr);
  c = config();
  c.params.F = -1;
  EXPECT_NE(Ch(c).setup_error(), nullptr);
  c = config();
  c.format = DbcOutputFormat::dbc;
  c.dbc_out.value.length = 16;
  c.dbc_out.value.factor = 0;
  EXPECT_NE(Ch(c).setup_error(), nullptr);
  c.dbc_out.value.factor = 1;
  EXPECT_EQ(Ch(c).setup_error(), nullptr);
  c.dbc_out.has_status = true;
  c.dbc_out.status.start_bit = 16;
  c.dbc_out.status.length = 3;
  EXPECT_NE(Ch(c).setup_error(), nullptr);
  c.dbc_out.status.length = 4;
  EXPECT_EQ(Ch(c).setup_error(), nullptr);
  c.dbc_out.len = 9;
  EXPECT_NE(Ch(c).setup_error(), nullptr);
}

}  // namespace
