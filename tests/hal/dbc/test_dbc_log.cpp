// read_dbc_samples / load_dbc_samples (qsmf/hal/host/dbc_log.hpp): the samples of one signal in
// a candump log, with every other frame accounted for.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/dbc_log.hpp"

namespace {

using namespace qsmf::hal;

// ABS_Status (0x1A4) in vehicle.dbc: YawRate 37|14@0- (0.01), AbsCounter 51|4@0+.
// Payload bytes 4..5 hold YawRate's bits (msb0 34..47), byte 6's low nibble the counter.
std::string abs_status(int yaw_raw, unsigned counter) {
  const unsigned v = unsigned(yaw_raw) & 0x3FFF;
  char b[32];
  snprintf(b, sizeof b, "1A4#00000000%02X%02X%02X00", (v >> 8) & 0x3F, v & 0xFF, counter & 0xF);
  return b;
}

TEST(DbcLog, SamplesAndCounts) {
  Dbc dbc;
  std::string err;
  ASSERT_TRUE(load_dbc(std::string(QSMF_DBC_DIR) + "/vehicle.dbc", dbc, err)) << err;
  DbcSource src;
  ASSERT_TRUE(resolve_signal(dbc, "ABS_Status.YawRate", "AbsCounter", src, err)) << err;
  std::string log;
  auto line = [&](int us, const std::string& frame) {
    char t[40];
    snprintf(t, sizeof t, "(1700000000.%06d) can0 ", us);
    log += t + frame + "\n";
  };
  line(0, abs_status(1234, 0));         // 12.34 deg/s
  line(10000, "1A0#0102030405060708");  // another message
  line(20000, abs_status(-100, 1));     // -1.00
  line(30000, abs_status(-100, 1));     // repeated counter
  line(40000, "1A4#00000000000000");    // 7 bytes
  line(50000, abs_status(8191, 4));     // 81.91 = max; 2 lost
  line(60000, abs_status(-8192, 5));    // -81.92 = min
  log += "# a comment line\n";
  line(70000, "1A4##00000000000000000");  // FD: wrong format
  std::istringstream in(log);
  std::vector<DbcLogSample> got;
  DbcLogCounts c;
  ASSERT_TRUE(read_dbc_samples(
      in, "x.log", src, [&](const DbcLogSample& s) { got.push_back(s); }, c, err))
      << err;
  ASSERT_EQ(got.size(), 4u);
  EXPECT_DOUBLE_EQ(got[0].value, 12.34);
  EXPECT_EQ(got[0].seconds, 1700000000u);
  EXPECT_EQ(got[0].micros, 0u);
  EXPECT_EQ(got[0].line, 1u);
  EXPECT_DOUBLE_EQ(got[1].value, -1.0);
  EXPECT_EQ(got[1].micros_since(got[0]), 20000);
  EXPECT_EQ(got[2].lost, 2u);
  EXPECT_FALSE(got[2].refused);  // 81.91 is the range's own bound
  EXPECT_DOUBLE_EQ(got[3].value, -81.92);
  EXPECT_EQ(c.frames, 8u);
  EXPECT_EQ(c.other_id, 1u);
  EXPECT_EQ(c.rejected[int(Reject::repeated)], 1u);
  EXPECT_EQ(c.rejected[int(Reject::wrong_length)], 1u);
  EXPECT_EQ(c.rejected[int(Reject::wrong_format)], 1u);
  EXPECT_EQ(c.lost, 2u);
  EXPECT_EQ(c.samples, 4u);
  EXPECT_EQ(c.refused, 0u);
  uint64_t rejected = 0;
  for (uint64_t r : c.rejected) rejected += r;
  EXPECT_EQ(c.frames, c.other_id + c.not_selected + rejected + c.samples);
  EXPECT_EQ(describe(c),
            "frames 8: samples 4 (refused 0), other identifiers 1, not selected by the multiplexor "
            "0, rejected 3 (format 1, length 1, repeated 1), lost 2");
}

TEST(DbcLog, RefusedAndMultiplexed) {
  Dbc dbc;
  std::string err;
  ASSERT_TRUE(
      parse_dbc("BO_ 256 M: 8 A\n SG_ Sel M : 0|8@1+ (1,0) [0|0] \"\" B\n"
                " SG_ V m3 : 8|32@1- (1,0) [-10|10] \"\" B\nSIG_VALTYPE_ 256 V : 1;\n",
                "m.dbc", dbc, err))
      << err;
  DbcSource src;
  ASSERT_TRUE(resolve_signal(dbc, "M.V", "", src, err)) << err;
  std::istringstream in(
      "(0.000001) can0 100#030000803F000000\n"    // 1.0f
      "(0.000002) can0 100#040000803F000000\n"    // Sel 4: another signal
      "(0.000003) can0 100#030000C07F000000\n"    // NaN
      "(0.000004) can0 100#0300002041000000\n"    // 10.0f: the bound
      "(0.000005) can0 100#0300003041000000\n");  // 11.0f: out of range
  std::vector<DbcLogSample> got;
  DbcLogCounts c;
  ASSERT_TRUE(read_dbc_samples(
      in, "m.log", src, [&](const DbcLogSample& s) { got.push_back(s); }, c, err));
  ASSERT_EQ(got.size(), 4u);
  EXPECT_FALSE(got[0].refused);
  EXPECT_TRUE(got[1].refused);
  EXPECT_TRUE(std::isnan(got[1].value));
  EXPECT_FALSE(got[2].refused);
  EXPECT_TRUE(got[3].refused);
  EXPECT_EQ(got[3].value, 11.0);
  EXPECT_EQ(c.not_selected, 1u);
  EXPECT_EQ(c.refused, 2u);
}

// radar/radar.dbc declares the signed RelSpeed [0|127.5]: every approach (a negative speed) is
// refused unless a range replaces it. The counts are python3-canmatrix's decoding of
// radar/radar.log (make_radar_log.py): 400 RadarTrack frames, 203 negative speeds, 4 impulses of
// -62 m/s beyond [-55|55], 40 RadarStatus frames.
TEST(DbcLog, RangeOverride) {
  const std::string dir = std::string(QSMF_DBC_DIR) + "/radar/";
  struct Case {
    DbcRange range;
    uint64_t refused;
    std::string tail;  // describe()'s words after "lost 0"
  } cases[] = {
      {DbcRange{}, 203, "; refused for range 203 (outside [0|127.5]), NaN or infinite 0"},
      {DbcRange{DbcRange::Kind::bounds, -55, 55}, 4,
       "; refused for range 4 (outside [-55|55]), NaN or infinite 0"},
      {DbcRange{DbcRange::Kind::off}, 0, ""},
  };
  for (const Case& c : cases) {
    std::vector<DbcLogSample> got;
    DbcLogCounts n;
    std::string err;
    ASSERT_TRUE(load_dbc_samples(dir + "radar.log", dir + "radar.dbc", "RadarTrack.RelSpeed",
                                 "Counter", c.range, got, n, err))
        << err;
    ASSERT_EQ(got.size(), 400u);
    EXPECT_EQ(n.other_id, 40u);
    EXPECT_EQ(n.refused, c.refused);
    EXPECT_EQ(n.refused_range, c.refused);
    EXPECT_EQ(describe(n), "frames 440: samples 400 (refused " + std::to_string(c.refused) +
                               "), other identifiers 40, not selected by the multiplexor 0, "
                               "rejected 0, lost 0" +
                               c.tail);
    size_t negative = 0;
    for (const DbcLogSample& s : got) {
      negative += s.value < 0;
      const bool inside =
          c.range.kind == DbcRange::Kind::off ||
          (c.range.kind == DbcRange::Kind::dbc ? s.value >= 0 : std::fabs(s.value) <= 55);
      EXPECT_EQ(s.refused, !inside) << s.value << " at line " << s.line;
    }
    EXPECT_EQ(negative, 203u);  // the values are the same whatever the range
  }
  // The old call is the DBC's range.
  std::vector<DbcLogSample> got;
  DbcLogCounts n;
  std::string err;
  ASSERT_TRUE(load_dbc_samples(dir + "radar.log", dir + "radar.dbc", "RadarTrack.RelSpeed", "", got,
                               n, err));
  EXPECT_EQ(n.refused_range, 203u);
}

// With the range off, NaN and infinities are still refused, counted apart from the range.
TEST(DbcLog, RangeOffStillRefusesNaN) {
  Dbc dbc;
  std::string err;
  ASSERT_TRUE(
      parse_dbc("BO_ 256 M: 8 A\n SG_ V : 0|32@1- (1,0) [-10|10] \"\" B\n"
                "SIG_VALTYPE_ 256 V : 1;\n",
                "f.dbc", dbc, err))
      << err;
  const std::string log =
      "(0.000001) can0 100#0000803F00000000\n"   // 1.0f
      "(0.000002) can0 100#0000C07F00000000\n"   // NaN
      "(0.000003) can0 100#0000807F00000000\n"   // +Inf
      "(0.000004) can0 100#0000A0C100000000\n";  // -20.0f: outside [-10|10]
  for (const bool off : {false, true}) {
    DbcSource src;
    ASSERT_TRUE(resolve_signal(dbc, "M.V", "",
                               DbcRange{off ? DbcRange::Kind::off : DbcRange::Kind::dbc}, src, err))
        << err;
    std::istringstream in(log);
    std::vector<DbcLogSample> got;
    DbcLogCounts c;
    ASSERT_TRUE(read_dbc_samples(
        in, "f.log", src, [&](const DbcLogSample& s) { got.push_back(s); }, c, err));
    ASSERT_EQ(got.size(), 4u);
    EXPECT_FALSE(got[0].refused);
    EXPECT_TRUE(got[1].refused);
    EXPECT_TRUE(got[2].refused);
    EXPECT_EQ(got[3].refused, !off);
    EXPECT_EQ(got[3].value, -20.0);
    EXPECT_EQ(c.refused, off ? 2u : 3u);
    EXPECT_EQ(c.refused_range, off ? 0u : 1u);
    EXPECT_NE(describe(c).find(off ? "; refused for range 0 (no range), NaN or infinite 2"
                                   : "; refused for range 1 (outside [-10|10]), NaN or infinite 2"),
              std::string::npos)
        << describe(c);
  }
}

TEST(DbcLog, Errors) {
  std::vector<DbcLogSample> got;
  DbcLogCounts c;
  std::string err;
  const std::string dir = QSMF_DBC_DIR;
  EXPECT_FALSE(load_dbc_samples("/nonexistent.log", dir + "/vehicle.dbc", "ABS_Status.YawRate", "",
                                got, c, err));
  EXPECT_EQ(err, "/nonexistent.log: cannot open the candump log: No such file or directory");
  EXPECT_FALSE(load_dbc_samples("/nonexistent.log", dir + "/vehicle.dbc", "ABS_Status.Yaw", "", got,
                                c, err));
  EXPECT_EQ(err.rfind("signal ABS_Status.Yaw: " + dir +
                          "/vehicle.dbc:49: message ABS_Status has no signal 'Yaw'",
                      0),
            0u)
      << err;
  Dbc dbc;
  ASSERT_TRUE(load_dbc(dir + "/vehicle.dbc", dbc, err));
  DbcSource src;
  ASSERT_TRUE(resolve_signal(dbc, "ABS_Status.YawRate", "", src, err));
  std::istringstream in("(1.000000) can0 1A4#0000000000000000\n\n(1.000001) can0 1A4#000\n");
  EXPECT_FALSE(read_dbc_samples(
      in, "bad.log", src, [&](const DbcLogSample& s) { got.push_back(s); }, c, err));
  EXPECT_EQ(err, "bad.log:3: column 23: odd number of hex digits in the data");
  EXPECT_EQ(got.size(), 1u);
}

}  // namespace
