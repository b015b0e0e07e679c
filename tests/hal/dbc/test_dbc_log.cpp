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
