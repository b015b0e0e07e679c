// The hosted DBC reader (qsmf/hal/host/dbc.hpp): what the test files hold, what it skips, the
// errors it gives ("file:line: what", one table row per kind of malformed text), resolve_signal()
// and format_dbc(). The decoded values themselves are checked against canmatrix by
// test_dbc_canmatrix.py.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/protocol_dbc.hpp"

namespace {

using namespace qsmf::hal;

std::string read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

Dbc load(const char* name) {
  Dbc d;
  std::string err;
  EXPECT_TRUE(load_dbc(std::string(QSMF_DBC_DIR) + "/" + name, d, err)) << err;
  return d;
}

TEST(DbcParse, VehicleFile) {
  const Dbc d = load("vehicle.dbc");
  EXPECT_EQ(d.nodes.size(), 7u);
  EXPECT_EQ(d.messages.size(), 12u);  // VECTOR__INDEPENDENT_SIG_MSG dropped
  EXPECT_EQ(d.find("VECTOR__INDEPENDENT_SIG_MSG"), nullptr);
  const DbcMessage* w = d.find("ABS_WheelSpeeds");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->id, (FrameId{416, false}));
  EXPECT_EQ(w->line, 43u);
  EXPECT_EQ(w->transmitter, "ABS");
  ASSERT_EQ(w->signals.size(), 4u);
  const DbcSignalDef& fr = w->signals[0];
  EXPECT_EQ(fr.name, "WheelSpeed_FR");
  EXPECT_EQ(fr.unit, "km/h");
  EXPECT_EQ(fr.receivers, (std::vector<std::string>{"ECM", "EPS", "GW"}));
  EXPECT_EQ(fr.signal.start_bit, 7);
  EXPECT_EQ(fr.signal.length, 16);
  EXPECT_EQ(fr.signal.order, ByteOrder::motorola);
  EXPECT_FALSE(fr.signal.is_signed);
  EXPECT_EQ(fr.signal.factor, 0.01);
  EXPECT_EQ(fr.signal.offset, -67.67);
  EXPECT_EQ(fr.signal.max, 250.0);
  const DbcMessage* eec1 = d.find("EEC1");
  ASSERT_NE(eec1, nullptr);
  EXPECT_EQ(eec1->id, (FrameId{0x0CF004FE, true}));
  EXPECT_FALSE(eec1->fd);
  EXPECT_TRUE(eec1->unsupported.empty());
  const DbcMessage* diag = d.find("DIAG_Response");
  ASSERT_NE(diag, nullptr);
  ASSERT_GE(diag->multiplexor, 0);
  EXPECT_EQ(diag->signals[size_t(diag->multiplexor)].name, "ServiceId");
  EXPECT_EQ(diag->find("OilPressure")->signal.mux_value, 17u);
  EXPECT_EQ(d.find("IMU_Yaw")->find("YawRateF")->signal.type, SignalType::float32);
  EXPECT_EQ(d.find("GW_Odometer")->find("OdometerM")->signal.type, SignalType::float64);
  // Parsed, marked, refused only when used.
  EXPECT_NE(d.find("EEC2")->unsupported.find("J1939"), std::string::npos);
  EXPECT_NE(d.find("DIAG_Extended")->unsupported.find("extended multiplexing"), std::string::npos);
}

TEST(DbcParse, RobotFileFd) {
  const Dbc d = load("robot.dbc");
  const DbcMessage* imu = d.find("IMU_Data");
  ASSERT_NE(imu, nullptr);
  EXPECT_TRUE(imu->fd);
  EXPECT_EQ(imu->len, 64);
  EXPECT_EQ(imu->id, (FrameId{0x720, true}));
  EXPECT_TRUE(d.find("TOF_Ranges")->fd);
  EXPECT_EQ(d.find("TOF_Ranges")->len, 16);
  EXPECT_FALSE(d.find("Axis0_Get_Encoder_Estimates")->fd);  // the default: StandardCAN
  EXPECT_EQ(d.find("Axis0_Get_Encoder_Estimates")->find("Vel_Estimate")->signal.type,
            SignalType::float32);
  EXPECT_EQ(d.find("Drive_Log")->find("Odometer")->signal.length, 63);
}

TEST(DbcParse, LineEndingsAndByteOrderMark) {
  const std::string text = read(std::string(QSMF_DBC_DIR) + "/vehicle.dbc");
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  Dbc a, b;
  std::string err;
  ASSERT_TRUE(parse_dbc(text, "v.dbc", a, err)) << err;
  ASSERT_TRUE(parse_dbc("\xEF\xBB\xBF" + crlf, "v.dbc", b, err)) << err;
  EXPECT_EQ(format_dbc(a), format_dbc(b));
  EXPECT_EQ(a.find("EPS_Steering")->line, b.find("EPS_Steering")->line);
}

// Every kind of malformed text: the error names the file, the line and what is wrong.
struct Bad {
  const char* text;
  int line;
  const char* says;
};

const char* const head = "VERSION \"\"\nNS_ :\n\tCM_\nBS_:\nBU_: A B\n";  // 5 lines

const Bad bad_cases[] = {
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\nXYZ_ 1;\n", 8,
     "unknown DBC keyword 'XYZ_'"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@2+ (1,0) [0|0] \"\" B\n", 7,
     "byte order (0 Motorola, 1 Intel) 2 is above 1"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|0@1+ (1,0) [0|0] \"\" B\n", 7, "length 0"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|65@1+ (1,0) [0|0] \"\" B\n", 7,
     "the length in bits 65 is above 64"},
    {"BO_ 100 M: 8 A\n SG_ S : 60|8@1+ (1,0) [0|0] \"\" B\n", 7, "do not fit message M of 8 bytes"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\n SG_ S : 8|8@1+ (1,0) [0|0] \"\" B\n", 8,
     "already has a signal of this name"},
    {"BO_ 100 M: 8 A\nBO_ 100 N: 8 A\n", 7, "is already message M"},
    {"BO_ 100 M: 8 A\nBO_ 101 M: 8 A\n", 7, "a message of this name is already defined at line 6"},
    {"BO_ 2048 M: 8 A\n", 6, "above 0x7FF for an 11-bit identifier"},
    {"BO_ 4294967295 M: 8 A\n", 6, "above 0x1FFFFFFF"},
    {"BO_ 100 M: 65 A\n", 6, "the message length in bytes 65 is above 64"},
    {"BO_ 100 M: 12 A\n", 6, "more than a classical CAN frame holds"},
    {"BO_ 100 M: 8\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\n", 6, "the transmitting node is missing"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0 [0|0] \"\" B\n", 7, "expected ')', got '['"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B,\n", 7, "a receiver name must follow ','"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1 (1,0) [0|0] \"\" B\n", 7,
     "expected '+' (unsigned) or '-' (signed)"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1e999,0) [0|0] \"\" B\n", 7, "out of the range of a double"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1.2.3,0) [0|0] \"\" B\n", 7, "malformed number"},
    {"BO_ 100 M: 8 A\n SG_ S x3 : 0|8@1+ (1,0) [0|0] \"\" B\n", 7, "not a multiplexer indicator"},
    {"BO_ 100 M: 8 A\n SG_ S m3 : 0|8@1+ (1,0) [0|0] \"\" B\n", 7, "has no multiplexor 'M'"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\nSIG_VALTYPE_ 100 S : 1;\n", 8,
     "an IEEE float signal has 32 bits"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\nSIG_VALTYPE_ 100 T : 0;\n", 8,
     "has no signal 'T'"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\nSIG_VALTYPE_ 101 S : 0;\n", 8,
     "which no BO_ defines"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\nSIG_VALTYPE_ 100 S : 3;\n", 8,
     "is above 2"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\nSIG_VALTYPE_ 100 S : 0\n", 8,
     "expected ';', got the end of the file"},
    {"CM_ \"never closed;\n\nBO_ 100 M: 8 A\n", 6, "string not closed"},
    {"CM_ BO_ 100 \"comment\"\nBA_ \"X\" 1;\n", 6,
     "CM_ statement not ended by ';' before the BA_ on line 7"},
    {"CM_ BO_ 100 \"comment\"", 6, "not ended by ';' before the end of the file"},
    {"SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\n", 6, "SG_ outside a message"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\xC3\xA9\" B\nBU_: N\xC3\xA9\n", 8,
     "a byte >= 0x80 outside a string"},
    {"BO_ 100 M: 8 A\n\x01\n", 7, "unexpected control character 0x01"},
    {"BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\n= 3\n", 8, "unexpected character '='"},
    {"BO_ 100 M: 16 A\nBA_ \"VFrameFormat\" BO_ 100 14;\n", 7,
     "no BA_DEF_ BO_ \"VFrameFormat\" ENUM lists the formats"},
    {"BO_ 100 M: 16 A\nBA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"StandardCAN_FD\";\nBA_ "
     "\"VFrameFormat\" BO_ 100 2;\n",
     8, "beyond the 2 formats"},
    {"BO_ 100 M: 8 A\nBA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"StandardCAN_FD\";\nBA_ "
     "\"VFrameFormat\" BO_ 101 1;\n",
     8, "which no BO_ defines"},
    {"BO_ 100 M: 13 A\nBA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"StandardCAN_FD\";\nBA_ "
     "\"VFrameFormat\" BO_ 100 1;\n",
     6, "not a CAN FD length"},
    {"BO_ 100 M: 8 A\nBA_DEF_ BO_ \"VFrameFormat\" INT 0 3;\n", 7,
     "expected type ENUM (or STRING)"},
    {"BO_ 100 M: 8 A\nBA_DEF_ XX_ \"Y\" INT 0 3;\n", 7, "expected BU_, BO_, SG_, EV_"},
    {"BO_ 100 M: 8 A\nSG_MUL_VAL_ 101 S M 1-1;\n", 7, "which no BO_ defines"},
    {"BS_: 500\n", 6, "BS_: expected ':'"},
    {"BO_ 100 M: 8 A\n SG_ S M : 0|8@1+ (1,0) [0|0] \"\" B\nSIG_VALTYPE_ 100 S : 1;\n", 8,
     "an IEEE float signal has 32 bits"},
    {"BO_ 100 M: 8 A\n SG_ S M : 0|32@1+ (1,0) [0|0] \"\" B\nSIG_VALTYPE_ 100 S : 1;\n", 7,
     "a multiplexor must be an integer signal"},
    {"42\n", 6, "expected a DBC keyword"},
};

TEST(DbcParse, ErrorsNameFileAndLine) {
  for (const Bad& b : bad_cases) {
    Dbc d;
    std::string err;
    const std::string text = std::string(head) + b.text;
    EXPECT_FALSE(parse_dbc(text, "bad.dbc", d, err)) << b.text;
    const std::string prefix = "bad.dbc:" + std::to_string(b.line) + ": ";
    EXPECT_EQ(err.rfind(prefix, 0), 0u) << "error: " << err << "\nexpected prefix: " << prefix;
    EXPECT_NE(err.find(b.says), std::string::npos) << "error: " << err << "\nexpected: " << b.says;
    EXPECT_TRUE(d.messages.empty()) << "the output is written only on success";
  }
}

TEST(DbcParse, MissingFile) {
  Dbc d;
  std::string err;
  EXPECT_FALSE(load_dbc("/nonexistent/x.dbc", d, err));
  EXPECT_EQ(err, "/nonexistent/x.dbc: cannot open the DBC file: No such file or directory");
}

TEST(DbcParse, SkipsWhatRealFilesCarry) {
  // Everything here but BO_/SG_/SIG_VALTYPE_/VFrameFormat is read only to its ';'.
  const std::string text =
      "VERSION \"1.0\"\nNS_ : NS_DESC_ CM_\n\tBA_DEF_\nBS_: 500 : 12,34\nBU_: A B\n"
      "VAL_TABLE_ T 1 \"one\" 0 \"zero\" ;\n"
      "BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B, A\n"
      "BO_TX_BU_ 100 : A,B;\nEV_ E: 0 [0|1] \"\" 0 1 DUMMY_NODE_VECTOR0 Vector__XXX;\nENVVAR_DATA_ "
      "E: 4;\n"
      "CM_ SG_ 100 S \"a ; and \\\" quote\nover lines BO_ 7\";\nCM_ \"global\";\n"
      "BA_DEF_ SG_ \"GenSigStartValue\" INT 0 100;\nBA_DEF_DEF_ \"GenSigStartValue\" 0;\n"
      "BA_ \"GenSigStartValue\" SG_ 100 S 5;\nBA_DEF_REL_ BU_SG_REL_ \"X\" INT 0 1;\nBA_REL_ \"X\" "
      "BU_SG_REL_ A SG_ 100 S 1;\n"
      "VAL_ 100 S 1 \"on\" 0 \"off\" ;\nSIG_GROUP_ 100 G 1 : S;\nSGTYPE_ T : 8@1+ (1,0) [0|1] \"\" "
      "0 , T;\n"
      "CAT_DEF_ 1 C 0 ;\nFILTER 0 ;\n";
  Dbc d;
  std::string err;
  ASSERT_TRUE(parse_dbc(text, "skip.dbc", d, err)) << err;
  ASSERT_EQ(d.messages.size(), 1u);
  EXPECT_EQ(d.messages[0].signals[0].receivers, (std::vector<std::string>{"B", "A"}));
  EXPECT_EQ(d.nodes, (std::vector<std::string>{"A", "B"}));
}

TEST(DbcParse, FrameFormatByNameAndDefault) {
  const std::string text =
      "BO_ 100 M: 64 A\nBO_ 101 N: 8 A\nBO_ 2147483750 X: 12 A\n"
      "BA_DEF_ BO_ \"VFrameFormat\" STRING ;\nBA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN_FD\";\n"
      "BA_ \"VFrameFormat\" BO_ 101 \"StandardCAN\";\n";
  Dbc d;
  std::string err;
  ASSERT_TRUE(parse_dbc(text, "ff.dbc", d, err)) << err;
  EXPECT_TRUE(d.find("M")->fd);
  EXPECT_FALSE(d.find("N")->fd);
  EXPECT_TRUE(d.find("X")->fd);
  EXPECT_EQ(d.find("X")->id, (FrameId{102, true}));
}

TEST(DbcResolve, SignalsAndErrors) {
  const Dbc d = load("vehicle.dbc");
  DbcSource s;
  std::string why;
  ASSERT_TRUE(resolve_signal(d, "ABS_Status.YawRate", "AbsCounter", s, why)) << why;
  EXPECT_EQ(s.id, (FrameId{420, false}));
  EXPECT_EQ(s.len, 8);
  EXPECT_TRUE(s.has_counter);
  EXPECT_EQ(s.counter.length, 4);
  EXPECT_EQ(s.value.length, 14);
  ASSERT_TRUE(resolve_signal(d, "DIAG_Response.OilPressure", "", s, why)) << why;
  EXPECT_EQ(s.value.mux, MuxRole::multiplexed);
  EXPECT_EQ(s.multiplexor.length, 8);
  EXPECT_FALSE(s.has_counter);

  const std::string dir = std::string(QSMF_DBC_DIR) + "/vehicle.dbc";
  struct Case {
    const char* signal;
    const char* counter;
    std::string says;
  } cases[] = {
      {"ABS_Status", "", "expected MESSAGE.SIGNAL, got 'ABS_Status'"},
      {"ABS_Statu.YawRate", "",
       "no message 'ABS_Statu' in " + dir + " (messages: ABS_WheelSpeeds, ABS_Status,"},
      {"ABS_Status.Yaw", "",
       dir + ":49: message ABS_Status has no signal 'Yaw' (signals: VehicleSpeed,"},
      {"EEC2.AccelPedalPos", "", dir + ":117: message EEC2: a J1939 message"},
      {"DIAG_Extended.Value", "", ":124: message DIAG_Extended: extended multiplexing"},
      {"ABS_Status.YawRate", "Nope", ":49: counter: message ABS_Status has no signal 'Nope'"},
      {"ABS_Status.YawRate", "LongAccel",
       ":54: counter ABS_Status.LongAccel: a rolling counter must be an unsigned"},
      {"ABS_Status.YawRate", "YawRate",
       ":55: signal ABS_Status.YawRate: the counter cannot be the filtered signal itself"},
      {"DIAG_Response.DiagCounter", "CoolantTemp",
       "a rolling counter must be an unsigned, not multiplexed"},
  };
  for (const Case& c : cases) {
    EXPECT_FALSE(resolve_signal(d, c.signal, c.counter, s, why)) << c.signal;
    EXPECT_NE(why.find(c.says), std::string::npos) << "why: " << why << "\nexpected: " << c.says;
  }
  Dbc r;
  std::string err;
  ASSERT_TRUE(parse_dbc("BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [10|5] \"\" B\n", "r.dbc", r, err))
      << err;
  EXPECT_FALSE(resolve_signal(r, "M.S", "", s, why));
  EXPECT_EQ(why,
            "r.dbc:2: signal M.S: its range [10|5] has min > max, so every value would be refused");
}

// A range override (--range, the node's range key) as every front end reads it.
TEST(DbcRangeText, ParseAndErrors) {
  DbcRange r;
  std::string why;
  ASSERT_TRUE(parse_range("off", r, why)) << why;
  EXPECT_EQ(r.kind, DbcRange::Kind::off);
  ASSERT_TRUE(parse_range("-55:55", r, why)) << why;
  EXPECT_EQ(r.kind, DbcRange::Kind::bounds);
  EXPECT_EQ(r.min, -55.0);
  EXPECT_EQ(r.max, 55.0);
  ASSERT_TRUE(parse_range("+1e-3:2.5E2", r, why)) << why;
  EXPECT_EQ(r.min, 1e-3);
  EXPECT_EQ(r.max, 250.0);
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {
      {"5:1", "'5:1' needs finite LO < HI (or off: no range)"},
      {"1:1", "'1:1' needs finite LO < HI (or off: no range)"},
      {"0:0", "'0:0' needs finite LO < HI (or off: no range)"},
      {"nan:5", "'nan:5' needs finite LO < HI (or off: no range)"},
      {"0:nan", "'0:nan' needs finite LO < HI (or off: no range)"},
      {"-inf:5", "'-inf:5' needs finite LO < HI (or off: no range)"},
      {"abc", "'abc' is not LO:HI or off"},
      {"5", "'5' is not LO:HI or off"},
      {"Off", "'Off' is not LO:HI or off"},
      {"", "'' is not LO:HI or off"},
      {"1:", "'1:' is not LO:HI or off (LO and HI numbers, such as -40:40)"},
      {":1", "':1' is not LO:HI or off (LO and HI numbers, such as -40:40)"},
      {"1:2:3", "'1:2:3' is not LO:HI or off (LO and HI numbers, such as -40:40)"},
      {"1 :2", "'1 :2' is not LO:HI or off (LO and HI numbers, such as -40:40)"},
      {"a:b", "'a:b' is not LO:HI or off (LO and HI numbers, such as -40:40)"},
      {"1e999:2", "'1e999:2' is not LO:HI or off (LO and HI numbers, such as -40:40)"},
  };
  for (const Case& c : cases) {
    r = DbcRange{DbcRange::Kind::off};
    EXPECT_FALSE(parse_range(c.text, r, why)) << c.text;
    EXPECT_EQ(why, c.says);
    EXPECT_EQ(r.kind, DbcRange::Kind::off) << "left as it was: " << c.text;
  }
  EXPECT_FALSE(parse_range(std::string_view("1:\x01"
                                            "2",
                                            4),
                           r, why));
  EXPECT_EQ(why.find('\x01'), std::string::npos) << "control bytes are escaped";
}

TEST(DbcResolve, RangeOverride) {
  Dbc d;
  std::string err;
  ASSERT_TRUE(
      parse_dbc("BO_ 1621 T: 8 A\n SG_ V : 23|12@0- (0.03125,0) [0|127.5] \"\" B\n"
                " SG_ W : 7|8@0+ (1,0) [10|5] \"\" B\n",
                "t.dbc", d, err))
      << err;
  DbcSource s;
  std::string why;
  ASSERT_TRUE(resolve_signal(d, "T.V", "", s, why)) << why;
  EXPECT_EQ(range_text(s.value), "[0|127.5]");
  ASSERT_TRUE(resolve_signal(d, "T.V", "", DbcRange{DbcRange::Kind::bounds, -55, 55}, s, why));
  EXPECT_EQ(range_text(s.value), "[-55|55]");
  EXPECT_EQ(s.value.length, 12);
  ASSERT_TRUE(resolve_signal(d, "T.V", "", DbcRange{DbcRange::Kind::off}, s, why));
  EXPECT_EQ(range_text(s.value), "no range");
  // A DBC range with min > max is refused as it was, unless a range replaces it.
  EXPECT_FALSE(resolve_signal(d, "T.W", "", DbcRange{}, s, why));
  EXPECT_EQ(why,
            "t.dbc:3: signal T.W: its range [10|5] has min > max, so every value would be "
            "refused");
  ASSERT_TRUE(resolve_signal(d, "T.W", "", DbcRange{DbcRange::Kind::off}, s, why)) << why;
  ASSERT_TRUE(resolve_signal(d, "T.W", "", DbcRange{DbcRange::Kind::bounds, 0, 200}, s, why));
  EXPECT_EQ(range_text(s.value), "[0|200]");
  // A hand-made override that parse_range would not have made.
  EXPECT_FALSE(resolve_signal(d, "T.V", "", DbcRange{DbcRange::Kind::bounds, 5, 1}, s, why));
  EXPECT_EQ(why, "the range [5|1] given for it needs finite min < max");
}

TEST(DbcFormat, RoundTrip) {
  for (const char* f : {"vehicle.dbc", "robot.dbc"}) {
    const Dbc d = load(f);
    const std::string once = format_dbc(d);
    Dbc again;
    std::string err;
    ASSERT_TRUE(parse_dbc(once, "again.dbc", again, err)) << err;
    EXPECT_EQ(format_dbc(again), once) << f;
  }
}

// Issue 24: the fuzzer's 37-byte input. A unit string that spans a line break used to be read and
// then written back as it was, so the writer's own file broke at it. The behaviour chosen: such a
// unit (or one with any other control byte) is refused at its line; comments may still span lines.
TEST(DbcParse, UnitWithLineBreakIsRefusedAtItsLine) {
  const std::string fuzz_input = "BO_ 8 X:6 A\nSG_ F:3|2@1-(1,0)[0|0]\"\n\"";
  ASSERT_EQ(fuzz_input.size(), 37u);
  for (const std::string& text :
       {fuzz_input, std::string("BO_ 8 X:6 A\n SG_ F : 3|2@1- (1,0) [0|0] \"a\r\nb\" A\n"),
        std::string("BO_ 8 X:6 A\n SG_ F : 3|2@1- (1,0) [0|0] \"a\x01\" A\n")}) {
    Dbc d;
    std::string err;
    EXPECT_FALSE(parse_dbc(text, "unit.dbc", d, err));
    EXPECT_EQ(err.rfind("unit.dbc:2: SG_ F: the unit string holds ", 0), 0u) << err;
    EXPECT_NE(err.find("only comments may hold line breaks"), std::string::npos) << err;
    EXPECT_TRUE(d.messages.empty());
  }
}

TEST(DbcFormat, UnitQuotesAndCommentLineBreaksReadBackTheSame) {
  const std::string text =
      "BO_ 8 X:6 A\n SG_ F : 3|2@1- (1,0) [0|0] \"deg\\\"C\\\\\" A\n"
      "CM_ BO_ 8 \"two\nlines\";\n";
  Dbc d;
  std::string err;
  ASSERT_TRUE(parse_dbc(text, "in.dbc", d, err)) << err;
  ASSERT_EQ(d.messages.size(), 1u);
  ASSERT_EQ(d.messages[0].signals.size(), 1u);
  EXPECT_EQ(d.messages[0].signals[0].unit, "deg\"C\\");
  const std::string once = format_dbc(d, {"two\nlines"});
  Dbc again;
  ASSERT_TRUE(parse_dbc(once, "again.dbc", again, err)) << err << "\n" << once;
  EXPECT_EQ(again.messages[0].signals[0].unit, "deg\"C\\");
  EXPECT_EQ(format_dbc(again, {"two\nlines"}), once);
}

}  // namespace

// protocol_dbc.hpp describes qsmf's frames as hal/qsmf.dbc does (that file is written by hand
// from PROTOCOL.md; canmatrix reads it in hal.dbc_canmatrix).
namespace {

void expect_same_signals(const DbcMessage& got, const DbcMessage& want) {
  ASSERT_EQ(got.signals.size(), want.signals.size()) << want.name;
  EXPECT_EQ(got.len, want.len);
  EXPECT_EQ(got.id, want.id);
  for (size_t i = 0; i < want.signals.size(); ++i) {
    const DbcSignalDef& a = got.signals[i];
    const DbcSignalDef& b = want.signals[i];
    EXPECT_EQ(a.name, b.name) << want.name;
    EXPECT_EQ(a.unit, b.unit) << want.name << "." << b.name;
    EXPECT_EQ(a.signal.start_bit, b.signal.start_bit) << b.name;
    EXPECT_EQ(a.signal.length, b.signal.length) << b.name;
    EXPECT_EQ(a.signal.order, b.signal.order) << b.name;
    EXPECT_EQ(a.signal.is_signed, b.signal.is_signed) << b.name;
    EXPECT_EQ(a.signal.factor, b.signal.factor) << b.name;
    EXPECT_NEAR(a.signal.min, b.signal.min, 1e-9 * std::fabs(b.signal.min)) << b.name;
    EXPECT_NEAR(a.signal.max, b.signal.max, 1e-9 * std::fabs(b.signal.max)) << b.name;
    EXPECT_EQ(a.signal.mux, b.signal.mux) << b.name;
    EXPECT_EQ(a.signal.mux_value, b.signal.mux_value) << b.name;
  }
}

TEST(ProtocolDbc, MatchesQsmfDbc) {
  Dbc q;
  std::string err;
  ASSERT_TRUE(load_dbc(QSMF_PROTOCOL_DBC, q, err)) << err;
  expect_same_signals(output_message({"EncoderAngleOut", "Angle", "Velocity", "deg", "deg/s"},
                                     {0x200, false}, 0.001, 0.01, "Node", "Consumer"),
                      *q.find("EncoderAngleOut"));
  expect_same_signals(
      output_message({"EncoderVelocityOut", "Velocity", "Acceleration", "deg/s", "deg/s^2"},
                     {0x201, false}, 0.01, 0.1, "Node", "Consumer"),
      *q.find("EncoderVelocityOut"));
  expect_same_signals(output_message({"UltrasonicOut", "Distance", "Velocity", "cm", "cm/s"},
                                     {0x210, false}, 0.001, 0.001, "Node", "Consumer"),
                      *q.find("UltrasonicOut"));
  expect_same_signals(status_message({0x700, false}, "Node", "Consumer"), *q.find("NodeStatus"));
}

}  // namespace

namespace {

TEST(DbcResolve, Output) {
  const Dbc d = load("robot.dbc");
  DbcOutput o;
  std::string why;
  ASSERT_TRUE(resolve_output(d, "Drive_WheelSpeeds", "LeftWheelSpeed", "LeftWheelCurrent",
                             "DriveCrc", "DriveCounter", o, why))
      << why;
  EXPECT_EQ(o.id, (FrameId{800, false}));
  EXPECT_TRUE(o.fd);
  EXPECT_EQ(o.len, 20);
  EXPECT_TRUE(o.has_derivative && o.has_status && o.has_counter);
  EXPECT_EQ(o.counter.length, 5);
  ASSERT_TRUE(resolve_output(d, "Axis0_Heartbeat", "Axis_State", "", "", "", o, why)) << why;
  EXPECT_FALSE(o.has_derivative || o.has_status || o.has_counter);
  EXPECT_FALSE(resolve_output(d, "Nope", "X", "", "", "", o, why));
  EXPECT_NE(why.find("no message 'Nope'"), std::string::npos) << why;
  EXPECT_FALSE(resolve_output(d, "Drive_WheelSpeeds", "Nope", "", "", "", o, why));
  EXPECT_NE(why.find("output value: message Drive_WheelSpeeds has no signal 'Nope'"),
            std::string::npos)
      << why;
  EXPECT_FALSE(
      resolve_output(d, "Drive_WheelSpeeds", "LeftWheelSpeed", "LeftWheelSpeed", "", "", o, why));
  EXPECT_NE(why.find("already receives another output"), std::string::npos) << why;
  // DriveMode has 3 bits: too few for the four status bits.
  EXPECT_FALSE(
      resolve_output(d, "Drive_WheelSpeeds", "LeftWheelSpeed", "", "DriveMode", "", o, why));
  EXPECT_NE(why.find("status signal must be an unsigned integer of at least 4 bits"),
            std::string::npos)
      << why;
}

}  // namespace
