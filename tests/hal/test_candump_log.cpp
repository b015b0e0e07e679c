// candump log reader/writer: exact format, every error reason, and agreement with can-utils'
// own parser (log2long and log2asc use parse_canframe, the function canplayer uses).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "qsmf/hal/host/candump_log.hpp"

#ifndef QSMF_LOG2LONG
#error "QSMF_LOG2LONG must name can-utils' log2long"
#endif
#ifndef QSMF_LOG2ASC
#error "QSMF_LOG2ASC must name can-utils' log2asc"
#endif

namespace {
using namespace qsmf::hal;

LogRecord must_parse(const std::string& line) {
  LogRecord r;
  const LogParse p = parse_log_line(line, r);
  EXPECT_TRUE(p.ok()) << line << ": " << to_string(p.error) << " at " << p.column;
  return r;
}

LogError error_of(const std::string& line) {
  LogRecord r;
  return parse_log_line(line, r).error;
}

TEST(CandumpLog, ParsesTheDesignExample) {
  const LogRecord r = must_parse("(1436509053.650713) vcan0 123#DEADBEEF");
  EXPECT_EQ(r.seconds, 1436509053u);
  EXPECT_EQ(r.micros, 650713u);
  EXPECT_EQ(r.interface, "vcan0");
  EXPECT_EQ(r.frame.id, 0x123u);
  EXPECT_FALSE(r.frame.extended);
  ASSERT_EQ(r.frame.len, 4);
  EXPECT_EQ(r.frame.data[0], 0xDE);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  std::string out;
  EXPECT_TRUE(format_log_line(r, out));
  EXPECT_EQ(out, "(1436509053.650713) vcan0 123#DEADBEEF");
}

TEST(CandumpLog, FormatsLikeCandump) {
  CanFrame f;
  f.id = 0x1ABCDE;
  f.extended = true;
  f.len = 2;
  f.data[0] = 0x0A;
  f.data[1] = 0xFF;
  EXPECT_EQ(format_log_line(12, 34, "vcan0", f), "(0000000012.000034) vcan0 001ABCDE#0AFF");
  CanFrame r;
  r.id = 0x7FF;
  r.rtr = true;
  r.len = 3;
  EXPECT_EQ(format_frame(r), "7FF#R3");
  r.len = 0;
  EXPECT_EQ(format_frame(r), "7FF#R");
  CanFrame fd;
  fd.id = 0x10;
  fd.fd = true;
  fd.fd_flags = fd_brs | fd_esi;
  fd.len = 12;
  for (int i = 0; i < 12; ++i) fd.data[i] = uint8_t(i);
  EXPECT_EQ(format_frame(fd), "010##3000102030405060708090A0B");
  CanFrame e;
  e.error = true;
  e.id = 0x4;
  e.len = 8;
  e.data[1] = 0x04;
  EXPECT_EQ(format_frame(e), "20000004#0004000000000000");
  uint64_t s;
  uint32_t us;
  LogWriter::split_ns(1436509053650713999ull, s, us);
  EXPECT_EQ(s, 1436509053u);
  EXPECT_EQ(us, 650713u);
}

TEST(CandumpLog, FlagsAndKinds) {
  LogRecord r = must_parse("(1.000000) vcan0 12345678#11");
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x12345678u);
  r = must_parse("(1.000000) vcan0 123#R5");
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.len, 5);
  r = must_parse("(1.000000) vcan0 123##2DEADBEEF");
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.fd_flags, fd_esi);
  EXPECT_EQ(r.frame.len, 4);
  r = must_parse("(1.000000) vcan0 20000080#");
  EXPECT_TRUE(r.frame.error);
  EXPECT_EQ(r.frame.id, 0x80u);
  r = must_parse("(1.000000) vcan0 1ab#de.ad.be.ef");
  EXPECT_EQ(r.frame.id, 0x1ABu);
  EXPECT_EQ(r.frame.len, 4);
  r = must_parse("(1.000000) vcan0 123#11 T");
  EXPECT_EQ(r.direction, 'T');
  r = must_parse("(1.000000)\tvcan0   123#11\r\n");
  EXPECT_EQ(r.frame.len, 1);
}

TEST(CandumpLog, EveryErrorReason) {
  const struct {
    const char* line;
    LogError e;
  } cases[] = {
      {"", LogError::empty_line},
      {"(1.000000) vcan0 123#DE\xC3\x84", LogError::non_ascii},
      {"(1.000000) vcan0 123#DE\x01", LogError::non_ascii},
      {"(1.000000) vc\x7Fn0 123#11", LogError::non_ascii},  // DEL is a control character
      {"1.000000) vcan0 123#11", LogError::no_open_paren},
      {"(.000000) vcan0 123#11", LogError::bad_seconds},
      {"(99999999999999999999.000000) vcan0 123#11", LogError::bad_seconds},
      {"(1) vcan0 123#11", LogError::no_fraction_dot},
      {"(1.0001) vcan0 123#11", LogError::bad_fraction},
      {"(1.0000001) vcan0 123#11", LogError::bad_fraction},
      {"(1.000000 vcan0 123#11", LogError::no_close_paren},
      {"(1.000000)", LogError::missing_interface},
      {"(1436509053.650713) vcan0", LogError::missing_frame},
      {"(1.000000) averyveryverylongname 123#11", LogError::interface_too_long},
      {"(1.000000) vcan0 12#11", LogError::bad_id_length},
      {"(1.000000) vcan0 1234#11", LogError::bad_id_length},
      {"(1.000000) vcan0 123", LogError::bad_id_length},
      {"(1.000000) vcan0 12G#11", LogError::bad_id_digit},
      {"(1.000000) vcan0 800#11", LogError::id_out_of_range},
      {"(1.000000) vcan0 40000000#11", LogError::id_out_of_range},
      {"(1.000000) vcan0 123##G11", LogError::bad_fd_flags},
      {"(1.000000) vcan0 123##", LogError::bad_fd_flags},
      {"(1.000000) vcan0 123#R9", LogError::bad_rtr},
      {"(1.000000) vcan0 123#R55", LogError::bad_rtr},
      {"(1.000000) vcan0 20000004#R", LogError::bad_rtr},
      {"(1.000000) vcan0 123#GG", LogError::bad_hex_digit},
      {"(1.000000) vcan0 123#ABC", LogError::odd_hex_digits},
      {"(1.000000) vcan0 123#112233445566778899", LogError::data_too_long},
      {"(1.000000) vcan0 123##0112233445566778899", LogError::bad_fd_length},
      {"(1.000000) vcan0 123#11 X", LogError::bad_direction},
      {"(1.000000) vcan0 123#11 R extra", LogError::trailing_garbage},
  };
  bool seen[32] = {};
  for (const auto& c : cases) {
    EXPECT_EQ(error_of(c.line), c.e) << c.line << " gave: " << to_string(error_of(c.line));
    seen[int(c.e)] = true;
  }
  for (int e = 1; e <= int(LogError::trailing_garbage); ++e)
    EXPECT_TRUE(seen[e]) << "no test line for " << to_string(LogError(e));
}

TEST(CandumpLog, ErrorsPointAtTheColumn) {
  LogRecord r;
  const LogParse p = parse_log_line("(1.000000) vcan0 123#11G2", r);
  EXPECT_EQ(p.error, LogError::bad_hex_digit);
  EXPECT_EQ(p.column, 23u);
}

TEST(CandumpLog, ReaderSkipsCommentsAndNamesTheBadLine) {
  std::istringstream in(
      "# a comment\n(1.000000) vcan0 123#11\n\n(2.000000) vcan0 456#\n(3.000000) vcan0 789#1\n");
  LogReader rd(in);
  LogRecord rec;
  ASSERT_TRUE(rd.next(rec));
  EXPECT_EQ(rec.frame.id, 0x123u);
  ASSERT_TRUE(rd.next(rec));
  EXPECT_EQ(rec.frame.id, 0x456u);
  EXPECT_FALSE(rd.next(rec));
  EXPECT_EQ(rd.error().error, LogError::odd_hex_digits);
  EXPECT_EQ(rd.line_number(), 5u);
  EXPECT_EQ(rd.describe_error(), "line 5, column 22: odd number of hex digits in the data");
}

// Property: format then parse gives the frame back, for random well-formed frames of every kind.
TEST(CandumpLog, RandomFramesRoundTrip) {
  uint32_t x = 12345;
  auto rnd = [&x]() {
    x = x * 1664525u + 1013904223u;
    return x >> 8;
  };
  const uint8_t fd_lens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int n = 0; n < 20000; ++n) {
    CanFrame f;
    const uint32_t kind = rnd() % 5;
    f.extended = rnd() % 2 == 0;
    f.id = rnd() & (f.extended ? eff_mask : sff_mask);
    if (kind == 0) {
      f.rtr = true;
      f.len = uint8_t(rnd() % 9);
    } else if (kind == 1) {
      f.fd = true;
      f.fd_flags = uint8_t(rnd() % 16);
      f.len = fd_lens[rnd() % 16];
    } else if (kind == 2) {
      f.error = true;
      f.extended = false;
      f.id = rnd() & eff_mask;
      f.len = 8;
    } else
      f.len = uint8_t(rnd() % 9);
    if (!f.rtr)
      for (int i = 0; i < f.len; ++i) f.data[i] = uint8_t(rnd());
    const uint64_t sec = uint64_t(rnd()) * 977u;
    const uint32_t us = rnd() % 1000000u;
    const std::string line = format_log_line(sec, us, "can0", f);
    LogRecord r;
    ASSERT_TRUE(parse_log_line(line, r).ok()) << line;
    EXPECT_EQ(r.seconds, sec);
    EXPECT_EQ(r.micros, us);
    EXPECT_EQ(r.frame.id, f.id) << line;
    EXPECT_EQ(r.frame.extended, f.extended) << line;
    EXPECT_EQ(r.frame.rtr, f.rtr) << line;
    EXPECT_EQ(r.frame.error, f.error) << line;
    EXPECT_EQ(r.frame.fd, f.fd) << line;
    EXPECT_EQ(r.frame.fd_flags, f.fd_flags) << line;
    ASSERT_EQ(r.frame.len, f.len) << line;
    for (int i = 0; i < f.len && !f.rtr; ++i) ASSERT_EQ(r.frame.data[i], f.data[i]) << line;
  }
}

// Property: any mutation of a valid line either parses or fails with a column inside the line,
// and never writes the record on failure.
TEST(CandumpLog, MutatedLinesFailCleanly) {
  const std::string base = "(1436509053.650713) vcan0 12345678##3DEADBEEF00112233445566778899AABB";
  const char alphabet[] = "0123456789ABCDEFabcdefRr#.() \t\x80xG";
  uint32_t x = 99;
  auto rnd = [&x]() {
    x = x * 1664525u + 1013904223u;
    return x >> 8;
  };
  int failed = 0;
  for (int n = 0; n < 20000; ++n) {
    std::string s = base;
    const int edits = 1 + int(rnd() % 3);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rnd() % s.size();
      switch (rnd() % 3) {
        case 0: s[at] = alphabet[rnd() % (sizeof alphabet - 1)]; break;
        case 1: s.erase(at, 1); break;
        default: s.insert(at, 1, alphabet[rnd() % (sizeof alphabet - 1)]); break;
      }
    }
    LogRecord r;
    r.interface = "untouched";
    const LogParse p = parse_log_line(s, r);
    if (!p.ok()) {
      ++failed;
      EXPECT_LE(p.column, s.size()) << s;
      EXPECT_EQ(r.interface, "untouched") << s;
    } else {
      std::string again;
      EXPECT_TRUE(format_log_line(r, again)) << s;
    }
  }
  EXPECT_GT(failed, 10000) << "most random edits should break the line";
}

// ---- against can-utils ------------------------------------------------------------------------

struct ToolFrame {
  bool ok = false;
  std::string id;  // as log2long prints it
  int len = -1;
  bool remote = false, error = false;
  std::vector<int> data;
};

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  return rc == 0 ? out : std::string("FAILED\n") + out;
}

std::string temp_file(const std::string& content) {
  char name[] = "/tmp/qsmf_candump_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  FILE* f = fdopen(fd, "w");
  fputs(content.c_str(), f);
  fclose(f);
  return name;
}

// What can-utils' parse_canframe makes of one log line (through log2long).
ToolFrame log2long(const std::string& line) {
  const std::string file = temp_file(line + "\n");
  const std::string out = run(std::string(QSMF_LOG2LONG) + " < " + file + " 2>/dev/null");
  std::remove(file.c_str());
  ToolFrame t;
  if (out.rfind("FAILED", 0) == 0 || out.empty()) return t;
  std::istringstream s(out);
  std::string ts, iface, len;
  s >> ts >> iface >> t.id >> len;
  t.ok = true;
  t.len = std::atoi(len.c_str() + 1);
  std::string tok;
  while (s >> tok) {
    if (tok == "remote") {
      t.remote = true;
      break;
    }
    if (tok == "ERRORFRAME") {
      t.error = true;
      break;
    }
    if (tok[0] == '\'') break;
    t.data.push_back(int(std::strtol(tok.c_str(), nullptr, 16)));
  }
  return t;
}

void expect_same_as_tool(const std::string& line) {
  SCOPED_TRACE(line);
  const ToolFrame t = log2long(line);
  ASSERT_TRUE(t.ok) << "log2long refused it";
  const LogRecord r = must_parse(line);
  char id[16];
  const uint32_t word = r.frame.error ? (r.frame.id | err_flag) : r.frame.id;
  std::snprintf(id, sizeof id, (r.frame.extended || r.frame.error) ? "%08X" : "%03X", word);
  EXPECT_EQ(t.id, id);
  EXPECT_EQ(t.len, r.frame.len);
  EXPECT_EQ(t.remote, r.frame.rtr);
  EXPECT_EQ(t.error, r.frame.error);
  if (!r.frame.rtr) {
    ASSERT_EQ(t.data.size(), size_t(r.frame.len));
    for (int i = 0; i < r.frame.len; ++i) EXPECT_EQ(t.data[size_t(i)], r.frame.data[i]) << i;
  }
  // And our writer's line means the same to can-utils.
  std::string again;
  ASSERT_TRUE(format_log_line(r, again));
  const ToolFrame t2 = log2long(again);
  EXPECT_TRUE(t2.ok) << again;
  EXPECT_EQ(t2.id, t.id);
  EXPECT_EQ(t2.len, t.len);
  EXPECT_EQ(t2.data, t.data);
}

TEST(CandumpVsCanUtils, LinesBothAccept) {
  const char* lines[] = {
      "(1436509053.650713) vcan0 123#DEADBEEF",
      "(1436509053.650713) vcan0 12345678#11",
      "(0000000001.000002) can1 7FF#",
      "(1.000000) vcan0 000#0011223344556677",
      "(1.000000) vcan0 1FFFFFFF#AA",
      "(1.000000) vcan0 123#R",
      "(1.000000) vcan0 123#R5",
      "(1.000000) vcan0 123#r8",
      "(1.000000) vcan0 00000123#R2",
      "(1.000000) vcan0 123##1DEADBEEF00112233",
      "(1.000000) vcan0 123##0",
      "(1.000000) vcan0 1ab##3000102030405060708090a0b",
      "(1.000000) vcan0 20000004#0004000000000000",
      "(1.000000) vcan0 1ab#de.ad.be.ef",
      "(1.000000) vcan0 123#11 R",
  };
  for (const char* l : lines) expect_same_as_tool(l);
  std::string fd64 = "(1.000000) vcan0 12345678##3";
  for (int i = 0; i < 64; ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02X", (i * 37) & 0xFF);
    fd64 += b;
  }
  expect_same_as_tool(fd64);
}

TEST(CandumpVsCanUtils, LinesBothReject) {
  const char* lines[] = {
      "(1.000000) vcan0 123#ABC",         // odd digits
      "(1.000000) vcan0 123#GG",          // bad hex
      "(1.000000) vcan0 12#11",           // 2-digit id
      "(1.000000) vcan0 1234#11",         // 4-digit id
      "(1.000000) vcan0 12G#11",          // bad id digit
      "(1.000000) vcan0 123##G11",        // bad FD flags
      "(1.000000) vcan0 123##",           // FD flags missing
      "(1.000000) vcan0 123#DE\xC3\x84",  // non-ASCII
      "(1436509053.650713) vcan0",        // truncated
      "(1436509053.650713)",              // truncated
  };
  for (const char* l : lines) {
    EXPECT_FALSE(log2long(l).ok) << "log2long accepted " << l;
    EXPECT_NE(error_of(l), LogError::none) << l;
  }
}

// Where canplayer quietly changes a frame, we refuse it (see candump_log.hpp). log2long shows
// what can-utils would have sent instead.
TEST(CandumpVsCanUtils, LinesCanUtilsAltersAndWeRefuse) {
  struct {
    const char* line;
    LogError ours;
    int tool_len;  // what can-utils makes of it
  } cases[] = {
      {"(1.000000) vcan0 123#112233445566778899", LogError::data_too_long, 8},  // 9th byte dropped
      {"(1.000000) vcan0 123##0112233445566778899", LogError::bad_fd_length, 9},  // no such FD DLC
      {"(1.000000) vcan0 800#11", LogError::id_out_of_range, 1},                  // 12-bit "id"
      {"(1.000000) vcan0 123#R9", LogError::bad_rtr, 0},                          // DLC ignored
  };
  for (const auto& c : cases) {
    const ToolFrame t = log2long(c.line);
    EXPECT_TRUE(t.ok) << c.line;
    EXPECT_EQ(t.len, c.tool_len) << c.line;
    EXPECT_EQ(error_of(c.line), c.ours) << c.line;
  }
}

// CAN FD flags: log2long does not print them, log2asc -f does (BRS and ESI columns).
TEST(CandumpVsCanUtils, FdFlagsThroughLog2asc) {
  for (int flags = 0; flags < 4; ++flags) {
    CanFrame f;
    f.id = 0x123;
    f.fd = true;
    f.fd_flags = uint8_t(flags);
    f.len = 12;
    const std::string line = format_log_line(1, 0, "vcan0", f);
    const std::string file = temp_file(line + "\n");
    const std::string out = run(std::string(QSMF_LOG2ASC) + " -f -I " + file + " vcan0");
    std::remove(file.c_str());
    const size_t at = out.find("CANFD");
    ASSERT_NE(at, std::string::npos) << out;
    std::istringstream s(out.substr(at));
    std::string canfd, ch, dir, id;
    int brs = -1, esi = -1, dlc = -1, len = -1;
    s >> canfd >> ch >> dir >> id >> brs >> esi >> dlc >> len;
    EXPECT_EQ(id, "123");
    EXPECT_EQ(brs, flags & 1) << line;
    EXPECT_EQ(esi, (flags >> 1) & 1) << line;
    EXPECT_EQ(dlc, 9);
    EXPECT_EQ(len, 12);
  }
}

}  // namespace
