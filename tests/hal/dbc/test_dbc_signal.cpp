// The freestanding DBC signal code (dbc_signal.hpp, rolling_counter.hpp, dbc_source.hpp): bit
// layouts worked out by hand from the DBC conventions (the canmatrix comparison covers the rest),
// raw <-> physical conversion at its edges, the range check, the rolling counter and the
// decoder's check order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "qsmf/hal/dbc_signal.hpp"
#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/rolling_counter.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using namespace qsmf::hal;

constexpr DbcSignal sig(unsigned start, unsigned len, ByteOrder o, bool is_signed = false,
                        double factor = 1, double offset = 0) {
  DbcSignal s;
  s.start_bit = uint16_t(start);
  s.length = uint8_t(len);
  s.order = o;
  s.is_signed = is_signed;
  s.factor = factor;
  s.offset = offset;
  return s;
}
constexpr ByteOrder I = ByteOrder::intel;
constexpr ByteOrder M = ByteOrder::motorola;

// ---- layouts worked out by hand ---------------------------------------------------------------

TEST(DbcSignal, IntelLayouts) {
  const uint8_t d[9] = {0xAB, 0xCD, 0xEF, 0x01, 0x23, 0x45, 0x67, 0x89, 0xFE};
  EXPECT_EQ(extract_raw(sig(0, 8, I), d), 0xABu);
  EXPECT_EQ(extract_raw(sig(4, 8, I), d), 0xDAu);     // high nibble of byte 0, low of byte 1
  EXPECT_EQ(extract_raw(sig(0, 16, I), d), 0xCDABu);  // little-endian
  EXPECT_EQ(extract_raw(sig(3, 1, I), d), 1u);        // 0xAB = 1010 1011: bit 3 is 1
  EXPECT_EQ(extract_raw(sig(2, 1, I), d), 0u);
  EXPECT_EQ(extract_raw(sig(0, 64, I), d), 0x8967452301EFCDABull);
  EXPECT_EQ(extract_raw(sig(8, 64, I), d), 0xFE8967452301EFCDull);  // 9 bytes: the FD case
  EXPECT_EQ(extract_raw(sig(4, 64, I), d), 0xE8967452301EFCDAull);  // unaligned, spans 9 bytes
}

TEST(DbcSignal, MotorolaLayouts) {
  const uint8_t d[9] = {0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE, 0xF0, 0x11};
  EXPECT_EQ(extract_raw(sig(7, 8, M), d), 0x12u);
  EXPECT_EQ(extract_raw(sig(7, 16, M), d), 0x1234u);  // big-endian from byte 0's MSB
  EXPECT_EQ(extract_raw(sig(3, 12, M), d), 0x234u);   // byte 0 bits 3..0, then byte 1
  EXPECT_EQ(extract_raw(sig(11, 10, M), d),
            0x115u);  // 0x4 (byte 1 bits 3..0), then 0x56 >> 2 = 0x15
  EXPECT_EQ(extract_raw(sig(7, 64, M), d), 0x123456789ABCDEF0ull);
  EXPECT_EQ(extract_raw(sig(3, 64, M), d), 0x23456789ABCDEF01ull);  // 9 bytes
  EXPECT_EQ(extract_raw(sig(0, 1, M), d), 0u);                      // 0x12: bit 0 is 0
  EXPECT_EQ(extract_raw(sig(1, 1, M), d), 1u);
  EXPECT_EQ(first_bit(sig(3, 12, M)), 4u);
  EXPECT_EQ(first_bit(sig(11, 10, M)), 12u);
  // The Toyota-style steering angle: 12-bit signed, 1.5 deg per bit.
  const uint8_t steer[2] = {0x0A, 0xBC};
  EXPECT_DOUBLE_EQ(decode_physical(sig(3, 12, M, true, 1.5), steer), (0xABC - 0x1000) * 1.5);
}

TEST(DbcSignal, LayoutFits) {
  EXPECT_TRUE(layout_fits(sig(0, 64, I), 8));
  EXPECT_FALSE(layout_fits(sig(1, 64, I), 8));
  EXPECT_TRUE(layout_fits(sig(7, 64, M), 8));
  EXPECT_FALSE(layout_fits(sig(6, 64, M), 8));  // first bit 1: one bit past the end
  EXPECT_TRUE(layout_fits(sig(56, 8, I), 8));
  EXPECT_FALSE(layout_fits(sig(57, 8, I), 8));
  EXPECT_TRUE(layout_fits(sig(504, 8, I), 64));
  EXPECT_FALSE(layout_fits(sig(0, 8, I), 0));
  EXPECT_FALSE(layout_fits(sig(0, 0, I), 8));
  EXPECT_FALSE(layout_fits(sig(0, 65, I), 64));
  DbcSignal f = sig(0, 16, I);
  f.type = SignalType::float32;
  EXPECT_FALSE(layout_fits(f, 8));
  f.length = 32;
  EXPECT_TRUE(layout_fits(f, 8));
  f.type = SignalType::float64;
  EXPECT_FALSE(layout_fits(f, 8));
}

TEST(DbcSignal, SignExtend) {
  EXPECT_EQ(sign_extend(0x1u, 1), -1);
  EXPECT_EQ(sign_extend(0x0u, 1), 0);
  EXPECT_EQ(sign_extend(0x7FFu, 12), 2047);
  EXPECT_EQ(sign_extend(0x800u, 12), -2048);
  EXPECT_EQ(sign_extend(0xFFFFFFFFFFFFFFFFull, 64), -1);
  EXPECT_EQ(sign_extend(0x8000000000000000ull, 64), std::numeric_limits<int64_t>::min());
  EXPECT_EQ(sign_extend(0x4000000000000000ull, 63), -0x4000000000000000ll);
}

TEST(DbcSignal, Ieee) {
  DbcSignal f = sig(0, 32, I);
  f.type = SignalType::float32;
  const uint8_t le[4] = {0x00, 0x00, 0xC0, 0x3F};  // 1.5f = 0x3FC00000
  EXPECT_EQ(decode_physical(f, le), 1.5);
  DbcSignal fm = sig(7, 32, M);
  fm.type = SignalType::float32;
  const uint8_t be[4] = {0x3F, 0xC0, 0x00, 0x00};
  EXPECT_EQ(decode_physical(fm, be), 1.5);
  DbcSignal d = sig(7, 64, M, false, 2.0, 1.0);
  d.type = SignalType::float64;
  const uint8_t dbe[8] = {0xC0, 0x09, 0x21, 0xFB, 0x54, 0x44, 0x2D, 0x18};  // -pi
  EXPECT_EQ(decode_physical(d, dbe), -3.141592653589793 * 2.0 + 1.0);
  const uint8_t nan[4] = {0x00, 0x00, 0xC0, 0x7F};
  EXPECT_TRUE(std::isnan(decode_physical(f, nan)));
  EXPECT_FALSE(in_range(f, decode_physical(f, nan)));
  const uint8_t inf[4] = {0x00, 0x00, 0x80, 0xFF};
  EXPECT_EQ(decode_physical(f, inf), -kInf);
  EXPECT_FALSE(in_range(f, -kInf));
}

// ---- insertion: every layout in a 16-byte payload round-trips and touches only its bits --------

TEST(DbcSignal, InsertExtractEveryLayout) {
  std::mt19937_64 rng(7);
  int checked = 0;
  for (ByteOrder o : {I, M}) {
    for (unsigned len = 1; len <= 64; ++len) {
      for (unsigned start = 0; start < 128; ++start) {
        const DbcSignal s = sig(start, len, o);
        if (!layout_fits(s, 16)) continue;
        uint8_t base[16], d[16], z[16] = {};
        for (auto& b : base) b = uint8_t(rng());
        std::memcpy(d, base, 16);
        const uint64_t v = rng() & (len == 64 ? ~0ull : (1ull << len) - 1);
        insert_raw(s, v, d);
        ASSERT_EQ(extract_raw(s, d), v) << "start " << start << " len " << len;
        // The same bits changed as when inserting all ones into zeros marks the signal's mask.
        insert_raw(s, ~0ull, z);
        for (int i = 0; i < 16; ++i)
          ASSERT_EQ(d[i] & ~z[i], base[i] & ~z[i]) << "byte " << i << " outside the signal";
        int ones = 0;
        for (uint8_t b : z) ones += __builtin_popcount(b);
        ASSERT_EQ(ones, int(len));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 12000);
}

// ---- physical -> raw ---------------------------------------------------------------------------

TEST(DbcSignal, FromPhysicalRoundsAndClamps) {
  bool sat = false;
  const DbcSignal u8 = sig(0, 8, I, false, 0.5, -10);
  EXPECT_EQ(from_physical(u8, -10.0, sat), 0u);
  EXPECT_EQ(from_physical(u8, 0.0, sat), 20u);
  EXPECT_EQ(from_physical(u8, 0.26, sat), 21u);  // 20.52 rounds to 21
  EXPECT_EQ(from_physical(u8, 0.24, sat), 20u);
  EXPECT_EQ(from_physical(u8, 117.5, sat), 255u);
  EXPECT_FALSE(sat);
  EXPECT_EQ(from_physical(u8, 117.8, sat), 255u);  // raw 255.6: beyond the range, clamped
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(from_physical(u8, -11.0, sat), 0u);
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(from_physical(u8, kNaN, sat), 0u);
  EXPECT_TRUE(sat);

  const DbcSignal s12 = sig(3, 12, M, true, 1.5);
  sat = false;
  EXPECT_EQ(from_physical(s12, -3072.0, sat), 0x800u);  // -2048 * 1.5: the most negative
  EXPECT_EQ(from_physical(s12, 3070.5, sat), 0x7FFu);
  EXPECT_EQ(from_physical(s12, -1.5, sat), 0xFFFu);
  EXPECT_FALSE(sat);
  EXPECT_EQ(from_physical(s12, 1e9, sat), 0x7FFu);
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(from_physical(s12, -kInf, sat), 0x800u);
  EXPECT_TRUE(sat);

  // [min|max] clamps before the raw range.
  DbcSignal r = sig(0, 16, I, false, 0.01);
  r.min = 0;
  r.max = 250;
  sat = false;
  EXPECT_EQ(from_physical(r, 300.0, sat), 25000u);
  EXPECT_TRUE(sat);

  // 64-bit signals at the edges of double.
  sat = false;
  EXPECT_EQ(from_physical(sig(0, 64, I), 1.8446744073709552e19, sat),
            ~0ull);  // 2^64: above the range
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(from_physical(sig(0, 64, I), 1.8446744073709550e19, sat), 18446744073709549568ull);
  EXPECT_FALSE(sat);
  EXPECT_EQ(from_physical(sig(0, 64, I, true), -9.2233720368547758e18, sat), 0x8000000000000000ull);
  EXPECT_FALSE(sat);
  EXPECT_EQ(from_physical(sig(0, 64, I, true), 9.2233720368547758e18, sat), 0x7FFFFFFFFFFFFFFFull);
  EXPECT_TRUE(sat);

  // IEEE: the value's bits, clamped to the float range.
  DbcSignal f = sig(0, 32, I);
  f.type = SignalType::float32;
  sat = false;
  EXPECT_EQ(from_physical(f, 1.5, sat), 0x3FC00000u);
  EXPECT_EQ(from_physical(f, 1e300, sat), 0x7F7FFFFFu);
  EXPECT_TRUE(sat);
  DbcSignal d = sig(0, 64, I, false, 2.0, 1.0);
  d.type = SignalType::float64;
  sat = false;
  EXPECT_EQ(from_physical(d, 4.0, sat), 0x3FF8000000000000ull);  // (4 - 1) / 2 = 1.5
  EXPECT_FALSE(sat);
}

TEST(DbcSignal, FromPhysicalInvertsToPhysical) {
  // Every raw value of a few integer signals comes back from its physical value.
  for (const DbcSignal& s : {sig(0, 12, I, true, 0.1, -40), sig(0, 10, M, false, 0.392157, 0),
                             sig(0, 16, I, false, -0.5, 3), sig(0, 16, I, true, 1e-6, 0)}) {
    const uint64_t n = uint64_t(1) << s.length;
    for (uint64_t raw = 0; raw < n; ++raw) {
      bool sat = false;
      ASSERT_EQ(from_physical(s, to_physical(s, raw), sat), raw) << raw;
      ASSERT_FALSE(sat);
    }
  }
}

TEST(DbcSignal, InRange) {
  DbcSignal s = sig(0, 16, I, false, 0.01, -67.67);
  EXPECT_TRUE(in_range(s, 1e9));  // [0|0]: no range given
  EXPECT_FALSE(in_range(s, kNaN));
  EXPECT_FALSE(in_range(s, kInf));
  s.min = 0;
  s.max = 250;
  EXPECT_TRUE(in_range(s, 0.0));
  EXPECT_TRUE(in_range(s, 250.0));
  EXPECT_TRUE(in_range(s, 250.004));  // within half a raw step
  EXPECT_FALSE(in_range(s, 250.006));
  EXPECT_FALSE(in_range(s, -0.006));
  DbcSignal f = sig(0, 32, I);
  f.type = SignalType::float32;
  f.min = -3.4;
  f.max = 3.4;
  EXPECT_TRUE(in_range(f, double(3.4f)));  // the float nearest 3.4 is above it
  EXPECT_FALSE(in_range(f, 3.4001));
}

// A range override (issue 18): only min and max change, and NaN and infinities stay refused
// however the range is set.
TEST(DbcSignal, RangeOverride) {
  DbcSignal s = sig(7, 12, M, true, 0.03125);  // a signed speed declared [0|127.5]
  s.min = 0;
  s.max = 127.5;
  EXPECT_FALSE(in_range(s, -20.0));

  const DbcSignal kept = with_range(s, DbcRange{});
  EXPECT_EQ(kept.min, 0.0);
  EXPECT_EQ(kept.max, 127.5);

  const DbcSignal off = with_range(s, DbcRange{DbcRange::Kind::off, 5, 6});  // bounds ignored
  EXPECT_FALSE(has_range(off));
  for (double v : {-64.0, -20.0, 0.0, 63.96875, 1e300, -1e300}) EXPECT_TRUE(in_range(off, v)) << v;
  for (double v : {kNaN, kInf, -kInf}) EXPECT_FALSE(in_range(off, v));

  const DbcSignal given = with_range(s, DbcRange{DbcRange::Kind::bounds, -55, 55});
  EXPECT_EQ(given.min, -55.0);
  EXPECT_EQ(given.max, 55.0);
  EXPECT_TRUE(in_range(given, -20.0));
  EXPECT_TRUE(in_range(given, -55.015625));  // half a raw step (0.03125 / 2) beyond the bound
  EXPECT_FALSE(in_range(given, -55.03125));
  EXPECT_FALSE(in_range(given, 56.0));
  EXPECT_FALSE(in_range(given, kNaN));
  // Everything else about the signal is as the DBC says.
  EXPECT_EQ(given.length, s.length);
  EXPECT_EQ(given.factor, s.factor);
  EXPECT_EQ(given.is_signed, s.is_signed);

  DbcSignal f = sig(0, 32, I);
  f.type = SignalType::float32;
  f.min = -1;
  f.max = 1;
  const DbcSignal f_off = with_range(f, DbcRange{DbcRange::Kind::off});
  EXPECT_TRUE(in_range(f_off, 3e38));
  EXPECT_FALSE(in_range(f_off, kInf));
  EXPECT_FALSE(in_range(f_off, kNaN));

  EXPECT_TRUE(valid_range(DbcRange{}));
  EXPECT_TRUE(valid_range(DbcRange{DbcRange::Kind::off}));
  EXPECT_TRUE(valid_range(DbcRange{DbcRange::Kind::bounds, -1, 1}));
  EXPECT_FALSE(valid_range(DbcRange{DbcRange::Kind::bounds, 5, 1}));
  EXPECT_FALSE(valid_range(DbcRange{DbcRange::Kind::bounds, 1, 1}));
  EXPECT_FALSE(valid_range(DbcRange{DbcRange::Kind::bounds, 0, 0}));  // would read as no range
  EXPECT_FALSE(valid_range(DbcRange{DbcRange::Kind::bounds, kNaN, 1}));
  EXPECT_FALSE(valid_range(DbcRange{DbcRange::Kind::bounds, 0, kNaN}));
  EXPECT_FALSE(valid_range(DbcRange{DbcRange::Kind::bounds, -kInf, 1}));
  EXPECT_FALSE(valid_range(DbcRange{DbcRange::Kind::bounds, 0, kInf}));
}

static_assert(with_range(DbcSignal{}, DbcRange{DbcRange::Kind::bounds, -2, 3}).max == 3.0,
              "set at compile time in firmware");

constexpr uint8_t be16[2] = {0x12, 0x34};
static_assert(extract_raw(sig(7, 16, M), be16) == 0x1234, "usable in constant expressions");

// ---- rolling counter -----------------------------------------------------------------------------

TEST(RollingCounter, GapsRepeatsWrap) {
  RollingCounter c(4);
  uint32_t lost = 99;
  EXPECT_TRUE(c.accept(14, lost));
  EXPECT_EQ(lost, 0u);
  EXPECT_TRUE(c.accept(15, lost));
  EXPECT_EQ(lost, 0u);
  EXPECT_TRUE(c.accept(0, lost));  // wraps at 16
  EXPECT_EQ(lost, 0u);
  EXPECT_FALSE(c.accept(0, lost));  // repeat
  EXPECT_TRUE(c.accept(3, lost));
  EXPECT_EQ(lost, 2u);
  EXPECT_TRUE(c.accept(2, lost));  // one behind: a step of 15, 14 lost (aliases, as documented)
  EXPECT_EQ(lost, 14u);
  EXPECT_TRUE(c.accept(0x13, lost));  // bits above the counter's are ignored
  EXPECT_EQ(lost, 0u);
  RollingCounter one(1);
  EXPECT_TRUE(one.accept(0, lost));
  EXPECT_FALSE(one.accept(0, lost));
  EXPECT_TRUE(one.accept(1, lost));
  EXPECT_EQ(lost, 0u);
  RollingCounter wide(32);
  EXPECT_TRUE(wide.accept(0xFFFFFFFFu, lost));
  EXPECT_TRUE(wide.accept(1, lost));
  EXPECT_EQ(lost, 1u);
}

// ---- the decoder ---------------------------------------------------------------------------------

DbcSource wheel_source() {
  DbcSource s;
  s.id = {0x123, false};
  s.len = 8;
  s.value = sig(7, 16, M, true, 0.001);
  s.value.min = -30;
  s.value.max = 30;
  s.value.mux = MuxRole::multiplexed;
  s.value.mux_value = 2;
  s.multiplexor = sig(56, 4, I);
  s.multiplexor.mux = MuxRole::multiplexor;
  s.has_counter = true;
  s.counter = sig(60, 4, I);
  return s;
}

CanFrame frame(uint32_t id, int16_t value, unsigned mux, unsigned counter) {
  CanFrame f;
  f.id = id;
  f.len = 8;
  f.data[0] = uint8_t(uint16_t(value) >> 8);
  f.data[1] = uint8_t(value & 0xFF);
  f.data[7] = uint8_t((counter << 4) | mux);
  return f;
}

TEST(DbcDecoder, CheckOrderAndCounts) {
  DbcDecoder dec(wheel_source());
  ASSERT_EQ(dec.setup_error(), nullptr);
  DbcReading r = dec.decode(frame(0x123, 1500, 2, 0));
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.selected);
  EXPECT_DOUBLE_EQ(r.value, 1.5);
  EXPECT_EQ(dec.decode(frame(0x124, 1500, 2, 1)).reject, Reject::wrong_id);
  CanFrame ext = frame(0x123, 1500, 2, 1);
  ext.extended = true;
  EXPECT_EQ(dec.decode(ext).reject, Reject::wrong_format);
  CanFrame fd = frame(0x123, 1500, 2, 1);
  fd.fd = true;
  EXPECT_EQ(dec.decode(fd).reject, Reject::wrong_format);
  CanFrame rtr = frame(0x123, 1500, 2, 1);
  rtr.rtr = true;
  EXPECT_EQ(dec.decode(rtr).reject, Reject::wrong_format);
  CanFrame err = frame(0x123, 1500, 2, 1);
  err.error = true;
  EXPECT_EQ(dec.decode(err).reject, Reject::wrong_format);
  CanFrame shorter = frame(0x123, 1500, 2, 1);
  shorter.len = 7;
  EXPECT_EQ(dec.decode(shorter).reject, Reject::wrong_length);
  EXPECT_EQ(dec.decode(frame(0x123, 1500, 2, 0)).reject,
            Reject::repeated);  // counter did not advance
  // Another multiplexor value: accepted (the counter advances) but no reading.
  r = dec.decode(frame(0x123, 1500, 1, 1));
  EXPECT_TRUE(r.ok());
  EXPECT_FALSE(r.selected);
  EXPECT_EQ(dec.not_selected(), 1u);
  // A gap of two counts, then a value beyond [min|max]: refused as out_of_range, lost counted.
  r = dec.decode(frame(0x123, 31000, 2, 4));
  EXPECT_EQ(r.reject, Reject::out_of_range);
  EXPECT_EQ(r.lost, 2u);
  r = dec.decode(frame(0x123, -29000, 2, 5));
  EXPECT_TRUE(r.selected);
  EXPECT_DOUBLE_EQ(r.value, -29.0);
  const DecodeCounters& c = dec.counters();
  EXPECT_EQ(c.accepted, 3u);
  EXPECT_EQ(c.rejected_by(Reject::wrong_id), 1u);
  EXPECT_EQ(c.rejected_by(Reject::wrong_format), 4u);
  EXPECT_EQ(c.rejected_by(Reject::wrong_length), 1u);
  EXPECT_EQ(c.rejected_by(Reject::repeated), 1u);
  EXPECT_EQ(c.rejected_by(Reject::out_of_range), 1u);
  EXPECT_EQ(c.lost, 2u);
}

TEST(DbcDecoder, SetupErrors) {
  DbcSource s = wheel_source();
  EXPECT_EQ(setup_error(s), nullptr);
  s.len = 9;
  EXPECT_NE(setup_error(s), nullptr);  // not classical
  s.fd = true;
  EXPECT_NE(setup_error(s), nullptr);  // not an FD length either
  s.len = 12;
  EXPECT_EQ(setup_error(s), nullptr);
  s = wheel_source();
  s.multiplexor.mux = MuxRole::none;
  EXPECT_NE(setup_error(s), nullptr);
  s = wheel_source();
  s.counter.length = 33;
  EXPECT_NE(setup_error(s), nullptr);
  s = wheel_source();
  s.counter.is_signed = true;
  EXPECT_NE(setup_error(s), nullptr);
  s = wheel_source();
  s.value.start_bit = 63;
  EXPECT_NE(setup_error(s), nullptr);
  s = wheel_source();
  s.id = {0x800, false};
  EXPECT_NE(setup_error(s), nullptr);
  // A hand-set range no value could pass.
  s = wheel_source();
  s.value.min = 40;
  EXPECT_STREQ(setup_error(s), "the signal's range has min > max or a NaN bound");
  s.value.min = kNaN;
  EXPECT_NE(setup_error(s), nullptr);
  s = wheel_source();
  s.value.max = kNaN;
  EXPECT_NE(setup_error(s), nullptr);
}

// The decoder with an overridden range: the same frames, other verdicts, the same counters.
TEST(DbcDecoder, RangeOverride) {
  auto decode_all = [](const DbcSource& src, const int16_t* raws, size_t n) {
    DbcDecoder dec(src);
    EXPECT_EQ(dec.setup_error(), nullptr);
    for (size_t i = 0; i < n; ++i) dec.decode(frame(0x123, raws[i], 2, unsigned(i % 16)));
    return dec.counters();
  };
  const int16_t raws[] = {1500, -29000, 31000, -32768, 32767, 0};  // wheel_source: [-30|30]
  DbcSource s = wheel_source();
  DecodeCounters c = decode_all(s, raws, 6);
  EXPECT_EQ(c.rejected_by(Reject::out_of_range), 3u);
  s.value = with_range(s.value, DbcRange{DbcRange::Kind::bounds, -1, 2});
  c = decode_all(s, raws, 6);
  EXPECT_EQ(c.accepted, 2u);  // 1.5 and 0
  EXPECT_EQ(c.rejected_by(Reject::out_of_range), 4u);
  s.value = with_range(s.value, DbcRange{DbcRange::Kind::off});
  c = decode_all(s, raws, 6);
  EXPECT_EQ(c.accepted, 6u);
  EXPECT_EQ(c.rejected_by(Reject::out_of_range), 0u);
}

}  // namespace
