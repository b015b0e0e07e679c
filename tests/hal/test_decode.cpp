// Decoders never trust a frame: layouts byte by byte, every wrong length, every 1/2/3-bit flip,
// wrong identifier and format, alive-counter gaps and repeats, out-of-range values.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/encode.hpp"

namespace {
using namespace qsmf::hal;

std::string hex(const CanFrame& f) {
  std::string s;
  char b[4];
  for (int i = 0; i < f.len; ++i) {
    std::snprintf(b, sizeof b, "%02X", f.data[i]);
    s += b;
  }
  return s;
}

// CRC over the data ID and the payload written out by hand (the layout, not the encoder).
uint8_t expected_crc(uint32_t id, bool ext, const uint8_t* payload, size_t n) {
  uint8_t buf[4 + 64];
  const uint32_t did = ext ? (id | 0x80000000u) : id;
  buf[0] = uint8_t(did);
  buf[1] = uint8_t(did >> 8);
  buf[2] = uint8_t(did >> 16);
  buf[3] = uint8_t(did >> 24);
  for (size_t i = 0; i < n; ++i) buf[4 + i] = payload[i];
  return crc8(buf, 4 + n);
}

TEST(Layout, EncoderBytes) {
  const CanFrame f = encode(default_encoder_id, EncoderMsg{0x12345678u, 0xBEEF, 0x5A});
  const uint8_t want[7] = {0x78, 0x56, 0x34, 0x12, 0xEF, 0xBE, 0x5A};
  ASSERT_EQ(f.len, 8);
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_FALSE(f.extended);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  EXPECT_EQ(f.data[7], expected_crc(0x100, false, want, 7)) << hex(f);
}

TEST(Layout, UltrasonicBytes) {
  const CanFrame f = encode(default_ultrasonic_id, UltrasonicMsg{4660, 0x0102, 7});
  const uint8_t want[5] = {0x34, 0x12, 0x02, 0x01, 0x07};
  ASSERT_EQ(f.len, 6);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  EXPECT_EQ(f.data[5], expected_crc(0x110, false, want, 5));
}

TEST(Layout, OutputBytesSignedInt24AndNibbles) {
  const CanFrame f = encode(FrameId{0x1ABCDEF0, true}, OutputMsg{-2, 0x123456, 0x5, 0xC});
  const uint8_t want[7] = {0xFE, 0xFF, 0xFF, 0x56, 0x34, 0x12, 0xC5};
  EXPECT_TRUE(f.extended);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  EXPECT_EQ(f.data[7], expected_crc(0x1ABCDEF0, true, want, 7));
  OutputMsg m;
  ASSERT_EQ(parse(f, FrameId{0x1ABCDEF0, true}, m), Reject::none);
  EXPECT_EQ(m.value, -2);
  EXPECT_EQ(m.derivative, 0x123456);
  EXPECT_EQ(m.status, 0x5);
  EXPECT_EQ(m.alive, 0xC);
}

TEST(Layout, OutputClampsToInt24) {
  OutputMsg m;
  const CanFrame f = encode(default_ultrasonic_out_id, OutputMsg{50000000, -50000000, 0, 0});
  ASSERT_EQ(parse(f, default_ultrasonic_out_id, m), Reject::none);
  EXPECT_EQ(m.value, i24_max);
  EXPECT_EQ(m.derivative, i24_min);
}

TEST(Layout, StatusBytesAndUnknownCounter) {
  const CanFrame f =
      encode(default_node_status_id, StatusMsg{StatusCounter::lost, 2, 0xA1B2C3D4u, 9});
  const uint8_t want[7] = {8, 2, 0xD4, 0xC3, 0xB2, 0xA1, 9};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  StatusMsg m;
  ASSERT_EQ(parse(f, default_node_status_id, m), Reject::none);
  EXPECT_EQ(m.counter, StatusCounter::lost);
  EXPECT_EQ(m.value, 0xA1B2C3D4u);
  CanFrame bad = f;
  bad.data[0] = status_counter_count;  // no such counter
  bad.data[7] = expected_crc(0x700, false, bad.data, 7);
  EXPECT_EQ(parse(bad, default_node_status_id, m), Reject::out_of_range);
}

// Every length 0..8 other than the layout's (and the FD lengths) is wrong_length, for each type.
template <class Msg> void every_wrong_length(FrameId id, const Msg& msg, uint8_t good) {
  for (uint8_t len = 0; len <= 8; ++len) {
    CanFrame f = encode(id, msg);
    if (len == good) continue;
    f.len = len;
    // Make the CRC right for the new length so only the length is wrong.
    if (len > 0)
      f.data[len - 1] = frame_crc8(crc_data_id(f.id, f.extended), f.data, uint8_t(len - 1));
    Msg out;
    EXPECT_EQ(parse(f, id, out), Reject::wrong_length) << "len " << int(len);
  }
}
TEST(Reject, EveryWrongLength) {
  every_wrong_length(default_encoder_id, EncoderMsg{1, 2, 3}, encoder_layout::len);
  every_wrong_length(default_ultrasonic_id, UltrasonicMsg{100, 2, 3}, ultrasonic_layout::len);
  every_wrong_length(default_encoder_angle_out_id, OutputMsg{1, 2, 0, 3}, output_layout::len);
  every_wrong_length(default_node_status_id, StatusMsg{}, status_layout::len);
}

TEST(Reject, WrongIdAndFormat) {
  const CanFrame good = encode(default_encoder_id, EncoderMsg{10, 20, 30});
  EncoderMsg m;
  ASSERT_EQ(parse(good, default_encoder_id, m), Reject::none);
  EXPECT_EQ(parse(good, default_ultrasonic_id, m), Reject::wrong_id);
  // Same number, other format: 29-bit 0x100 is a different identifier on the bus.
  EXPECT_EQ(parse(good, FrameId{0x100, true}, m), Reject::wrong_format);
  CanFrame f = good;
  f.rtr = true;
  EXPECT_EQ(parse(f, default_encoder_id, m), Reject::wrong_format);
  f = good;
  f.fd = true;
  EXPECT_EQ(parse(f, default_encoder_id, m), Reject::wrong_format);
  f = good;
  f.error = true;
  EXPECT_EQ(parse(f, default_encoder_id, m), Reject::wrong_format);
  // A frame valid for 0x100 re-sent on 0x101 fails the data-ID CRC.
  f = good;
  f.id = 0x101;
  EXPECT_EQ(parse(f, FrameId{0x101, false}, m), Reject::bad_crc);
}

// Every single, double and triple bit flip of a valid frame is caught (bad_crc), for each type.
template <class Msg> void every_flip(FrameId id, const Msg& msg) {
  const CanFrame good = encode(id, msg);
  const int bits = good.len * 8;
  long caught = 0, tried = 0;
  Msg out;
  for (int a = 0; a < bits; ++a) {
    CanFrame f = good;
    f.data[a / 8] ^= uint8_t(1u << (a % 8));
    ++tried;
    caught += parse(f, id, out) == Reject::bad_crc;
    for (int b = a + 1; b < bits; ++b) {
      CanFrame g = f;
      g.data[b / 8] ^= uint8_t(1u << (b % 8));
      ++tried;
      caught += parse(g, id, out) == Reject::bad_crc;
      for (int c = b + 1; c < bits; ++c) {
        CanFrame h = g;
        h.data[c / 8] ^= uint8_t(1u << (c % 8));
        ++tried;
        caught += parse(h, id, out) == Reject::bad_crc;
      }
    }
  }
  const long n = bits;
  EXPECT_EQ(tried, n + n * (n - 1) / 2 + n * (n - 1) * (n - 2) / 6);
  EXPECT_EQ(caught, tried) << "some 1-3 bit flips were not caught";
}
TEST(Reject, EveryOneTwoThreeBitFlipCaughtByCrc) {
  every_flip(default_encoder_id, EncoderMsg{0xFFFFFFFFu, 0x1234, 0xFF});
  every_flip(default_ultrasonic_id, UltrasonicMsg{5000, 0xFFFF, 0});
  every_flip(default_encoder_velocity_out_id, OutputMsg{-1, 1, 0xF, 0xF});
  every_flip(FrameId{0x1FFFFFFF, true}, StatusMsg{StatusCounter::uptime_s, 255, 1, 1});
}

// Through the stateful decoder, a flipped frame is counted under bad_crc and does not disturb the
// alive counter: the next good frame is not a gap.
TEST(Decoder, FlippedFrameCountedNotTracked) {
  EncoderDecoder d{{}};
  EXPECT_TRUE(d.decode(encode(default_encoder_id, EncoderMsg{0, 0, 10})).ok());
  for (int bit = 0; bit < 64; ++bit) {
    CanFrame f = encode(default_encoder_id, EncoderMsg{5, 1, 11});
    f.data[bit / 8] ^= uint8_t(1u << (bit % 8));
    EXPECT_EQ(d.decode(f).reject, Reject::bad_crc) << bit;
  }
  const auto r = d.decode(encode(default_encoder_id, EncoderMsg{5, 1, 11}));
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(d.counters().rejected_by(Reject::bad_crc), 64u);
  EXPECT_EQ(d.counters().accepted, 2u);
  EXPECT_EQ(d.counters().lost, 0u);
}

TEST(Decoder, AliveGapsCountLostFramesIncludingWrap) {
  UltrasonicDecoder d{{}};
  const uint8_t seq[] = {250, 251, 253, 255, 0, 4, 5};
  const uint32_t lost[] = {0, 0, 1, 1, 0, 3, 0};
  for (size_t i = 0; i < sizeof seq; ++i) {
    const auto r = d.decode(encode(default_ultrasonic_id, UltrasonicMsg{1000, 0, seq[i]}));
    EXPECT_TRUE(r.ok()) << i;
    EXPECT_EQ(r.lost, lost[i]) << "counter " << int(seq[i]);
  }
  EXPECT_EQ(d.counters().lost, 5u);
  // 255 frames missing is the largest visible gap: 5 -> 5 + 256 = repeat, 5 -> 4 is 254 lost.
  const auto r = d.decode(encode(default_ultrasonic_id, UltrasonicMsg{1000, 0, 4}));
  EXPECT_EQ(r.lost, 254u);
}

TEST(Decoder, RepeatedCounterRejected) {
  EncoderDecoder d{{}};
  const CanFrame f = encode(default_encoder_id, EncoderMsg{100, 0, 42});
  EXPECT_TRUE(d.decode(f).ok());
  EXPECT_EQ(d.decode(f).reject, Reject::repeated);
  EXPECT_EQ(d.decode(f).reject, Reject::repeated);
  EXPECT_EQ(d.counters().rejected_by(Reject::repeated), 2u);
  const auto r = d.decode(encode(default_encoder_id, EncoderMsg{101, 0, 43}));
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.lost, 0u);
}

TEST(Decoder, OutputAliveIsFourBits) {
  OutputDecoder d{default_ultrasonic_out_id};
  uint8_t a = 0;
  for (int i = 0; i < 40; ++i) {
    const auto r = d.decode(encode(default_ultrasonic_out_id, OutputMsg{i, 0, 0, a}));
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(r.lost, 0u);
    a = uint8_t((a + 1) & 0xF);
  }
  const auto r =
      d.decode(encode(default_ultrasonic_out_id, OutputMsg{0, 0, 0, uint8_t((a + 3) & 0xF)}));
  EXPECT_EQ(r.lost, 3u);
}

TEST(Decoder, UltrasonicRangeAndNoEcho) {
  UltrasonicDecoder d{{default_ultrasonic_id, 30000}};
  EXPECT_TRUE(d.decode(encode(default_ultrasonic_id, UltrasonicMsg{30000, 0, 0})).ok());
  EXPECT_EQ(d.decode(encode(default_ultrasonic_id, UltrasonicMsg{30001, 0, 1})).reject,
            Reject::out_of_range);
  EXPECT_EQ(d.decode(encode(default_ultrasonic_id, UltrasonicMsg{0xFFFE, 0, 2})).reject,
            Reject::out_of_range);
  const auto r = d.decode(encode(default_ultrasonic_id, UltrasonicMsg{no_echo, 0, 3}));
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.msg.has_echo());
  EXPECT_EQ(r.lost, 0u) << "an out-of-range frame still advances the alive counter";
  EXPECT_EQ(d.counters().rejected_by(Reject::out_of_range), 2u);
}

TEST(Decoder, EncoderDeltaLimitSurvivesWrapAndScalesWithLoss) {
  EncoderDecoder d{{default_encoder_id, 100}};
  EXPECT_TRUE(d.decode(encode(default_encoder_id, EncoderMsg{0xFFFFFFC0u, 0, 0})).ok());
  // 0xFFFFFFC0 -> 0x00000020 is +96 counts across the wrap: plausible.
  EXPECT_TRUE(d.decode(encode(default_encoder_id, EncoderMsg{0x00000020u, 0, 1})).ok());
  // -100 is still fine, -101 is not.
  EXPECT_TRUE(d.decode(encode(default_encoder_id, EncoderMsg{0xFFFFFFBCu, 0, 2})).ok());
  EXPECT_EQ(d.decode(encode(default_encoder_id, EncoderMsg{0xFFFFFFBCu - 101u, 0, 3})).reject,
            Reject::out_of_range);
  // The jump re-primes: the next delta is from the jumped count.
  EXPECT_TRUE(
      d.decode(encode(default_encoder_id, EncoderMsg{0xFFFFFFBCu - 101u + 50u, 0, 4})).ok());
  // Two frames lost: 3 periods may cover 300 counts.
  const auto r = d.decode(encode(default_encoder_id, EncoderMsg{0xFFFFFFBCu - 51u + 290u, 0, 7}));
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.lost, 2u);
}

TEST(Decoder, CountersAddUp) {
  EncoderDecoder d{{}};
  uint32_t frames = 0;
  for (uint8_t i = 0; i < 50; ++i) {
    CanFrame f = encode(default_encoder_id, EncoderMsg{i, 0, uint8_t(i / 2)});  // every 2nd repeats
    if (i % 7 == 0) f.data[3] ^= 0x10;                                          // some bad CRCs
    if (i % 11 == 0) f.len = 7;                                                 // some short
    d.decode(f);
    ++frames;
  }
  const DecodeCounters& c = d.counters();
  EXPECT_EQ(c.accepted + c.rejected_total(), frames);
  EXPECT_GT(c.rejected_by(Reject::repeated), 0u);
  EXPECT_GT(c.rejected_by(Reject::bad_crc), 0u);
  EXPECT_GT(c.rejected_by(Reject::wrong_length), 0u);
}

TEST(Decoder, CountersSaturate) {
  DecodeCounters c;
  c.lost = 0xFFFFFFF0u;
  c.count(Reject::none, 100);
  EXPECT_EQ(c.lost, 0xFFFFFFFFu);
}

TEST(Reject, NamesAreDistinct) {
  for (uint8_t a = 0; a < reject_reason_count; ++a)
    for (uint8_t b = uint8_t(a + 1); b < reject_reason_count; ++b)
      EXPECT_STRNE(to_string(Reject(a)), to_string(Reject(b)));
}

}  // namespace
