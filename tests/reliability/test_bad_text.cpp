// Bad-input table: control bytes in text, through every reader of text a user reaches: qsmf-filter's
// input lines (plain and --csv), the shared recording reader under qsmf-sim's CSV input, the
// node's configuration and candump logs. Each row is one byte (every control byte: 0x00-0x1F but
// tab and the line end, and DEL) placed inside a value; every reader must refuse the line, name
// its line and column, and show the byte escaped ("\x00"): no message holds a raw control byte,
// so none is cut short at a NUL (issue 15).
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "config.hpp"
#include "input_lines.hpp"
#include "options.hpp"
#include "qsmf/hal/host/candump_log.hpp"
#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/sim/trace.hpp"

namespace {

struct ByteRow {
  std::string name;
  char byte;
};

std::vector<ByteRow> byte_rows() {
  std::vector<ByteRow> rows;
  for (int b = 0; b < 0x20; ++b)
    if (b != '\t' && b != '\n') {
      char name[16];
      std::snprintf(name, sizeof name, "byte_0x%02x", b);
      rows.push_back({name, char(b)});
    }
  rows.push_back({"byte_0x7f", '\x7f'});
  return rows;
}

// "\x00" for byte 0: written out independently of escape_byte().
std::string hex(char b) {
  char s[8];
  std::snprintf(s, sizeof s, "\\x%02x", unsigned(static_cast<unsigned char>(b)));
  return s;
}

::testing::AssertionResult no_raw_control_byte(const std::string& msg) {
  for (char c : msg)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == '\x7f')
      return ::testing::AssertionFailure() << "raw byte " << hex(c) << " in the message";
  return ::testing::AssertionSuccess();
}

// The message InputLines gives for the lines of `text`, or "" if it takes them all.
std::string filter_error(const qsmf::cli::Options& o, const std::string& text) {
  qsmf::cli::InputLines in(o);
  std::istringstream s(text);
  std::string line;
  try {
    while (std::getline(s, line)) in.read(line);
  } catch (const qsmf::cli::UsageError& e) { return e.what(); }
  return "";
}

std::string sim_error(const std::string& text) {
  std::istringstream s(text);
  try {
    qsmf::sim::read_csv_trace(s, "f.csv", 0.001, "u", "");
  } catch (const std::exception& e) { return e.what(); }
  return "";
}

std::string config_error(const std::string& text) {
  qsmf::node::NodeConfig c;
  std::string err;
  if (qsmf::node::parse_config(text, "n.conf", c, err)) return "";
  return err;
}

// The value "2<byte>3" as it goes into a reader, and as a message must show it.
struct BadValue {
  explicit BadValue(char b) : text(std::string("2") + b + "3"), shown("'2" + hex(b) + "3'") {}
  std::string text, shown;
};

// One gtest per reader (one ctest each), every row inside it; a failure names its row.
TEST(ControlBytes, QsmfFilterRefusesTheLineNamingLineAndCharacter) {
  for (const ByteRow& row : byte_rows()) {
    SCOPED_TRACE(row.name);
    const BadValue v(row.byte);
    const std::string msg = filter_error({}, "1\n2\n" + v.text + "\n4\n");
    EXPECT_EQ(msg, "line 3, character 2: control character " + hex(row.byte) + " in " + v.shown);
    EXPECT_TRUE(no_raw_control_byte(msg));
  }
}

TEST(ControlBytes, QsmfFilterCsvNamesLineColumnAndCharacter) {
  for (const ByteRow& row : byte_rows()) {
    SCOPED_TRACE(row.name);
    const BadValue v(row.byte);
    qsmf::cli::Options o;
    o.csv = true;
    o.column = "2";
    const std::string msg = filter_error(o, "0,1\n0,2\n0," + v.text + "\n");
    EXPECT_EQ(msg, "line 3, column 2, character 4: control character " + hex(row.byte) + " in " +
                       v.shown);
    EXPECT_TRUE(no_raw_control_byte(msg));
    // In a column that is not read, and in the header, the line is refused all the same.
    const std::string other = filter_error(o, "0,1\n" + v.text + ",2\n");
    EXPECT_EQ(other.rfind("line 2, column 1, character 2: control character ", 0), 0u) << other;
    o.column = "pos";
    const std::string head = filter_error(o, "t,p" + std::string(1, row.byte) + "os\n0,1\n");
    EXPECT_EQ(head.rfind("line 1, column 2, character 4: control character ", 0), 0u) << head;
  }
}

TEST(ControlBytes, QsmfSimCsvNamesFileLineColumnAndItsName) {
  for (const ByteRow& row : byte_rows()) {
    SCOPED_TRACE(row.name);
    const BadValue v(row.byte);
    const std::string msg = sim_error("u,v\n1,1\n2,1\n" + v.text + ",4\n3,3\n");
    EXPECT_EQ(msg, "f.csv:4:2: column 'u': control character " + hex(row.byte) + " in " + v.shown);
    EXPECT_TRUE(no_raw_control_byte(msg));
    const std::string other = sim_error("u,v\n1,1\n2," + v.text + "\n3,3\n");
    EXPECT_EQ(other.rfind("f.csv:3:4: column 'v': control character ", 0), 0u) << other;
  }
}

TEST(ControlBytes, NodeConfigNamesFileLineColumnAndKey) {
  const std::string head =
      "[channel a]\nsensor = encoder\ninput_id = 0x100\nalpha = 2\nT = 0.001\n";
  for (const ByteRow& row : byte_rows()) {
    SCOPED_TRACE(row.name);
    const BadValue v(row.byte);
    const std::string msg = config_error(head + "F = " + v.text + "\n");
    EXPECT_EQ(msg, "n.conf:6:6: key 'F': control character " + hex(row.byte) + " in " + v.shown);
    EXPECT_TRUE(no_raw_control_byte(msg));
    // In a key, a section name or a comment: the line is refused, quoted whole.
    const std::string key = config_error(head + "F" + row.byte + " = 2\n");
    EXPECT_EQ(key.rfind("n.conf:6:2: control character ", 0), 0u) << key;
    EXPECT_TRUE(no_raw_control_byte(key));
    const std::string section = config_error("[chan" + std::string(1, row.byte) + "nel a]\n");
    EXPECT_EQ(section.rfind("n.conf:1:6: control character ", 0), 0u) << section;
    const std::string comment = config_error(head + "F = 2  # " + row.byte + "x\n");
    EXPECT_EQ(comment.rfind("n.conf:6:10: control character ", 0), 0u) << comment;
  }
}

TEST(ControlBytes, CandumpReaderNamesLineColumnAndTheByte) {
  for (const ByteRow& row : byte_rows()) {
    SCOPED_TRACE(row.name);
    std::istringstream in("(1436509053.650713) vcan0 123#00\n(1436509053.650713) vcan0 123#00" +
                          std::string(1, row.byte) + "11\n");
    qsmf::hal::LogReader reader(in);
    qsmf::hal::LogRecord rec;
    while (reader.next(rec)) {}
    const std::string msg = reader.describe_error();
    EXPECT_EQ(msg, "line 2, column 33: non-ASCII or control character " + hex(row.byte));
    EXPECT_TRUE(no_raw_control_byte(msg));
  }
}

TEST(ControlBytes, TheTableHoldsEveryControlByte) {
  EXPECT_EQ(byte_rows().size(), 31u);  // 0x00-0x1F without tab and LF, and DEL
}

// Not control bytes: a CRLF line end, and tab (a blank; inside a number it is simply not one,
// and the message shows it escaped).
TEST(TextReaders, CrlfAndTabAreNotControlBytes) {
  EXPECT_EQ(filter_error({}, "1\r\n2\r\n\r\n3\r\n"), "");
  EXPECT_EQ(sim_error("u\r\n1\r\n2\r\n"), "");
  qsmf::cli::Options o;
  qsmf::cli::InputLines in(o);
  EXPECT_EQ(in.not_a_number("2\t3"), "line 0: '2\\x093' is not a number");
  EXPECT_EQ(sim_error("u\n1\n2\t3\n"), "f.csv:3: column 'u': '2\\x093' is not a number");
}

// Bytes from 0x80 on are text (UTF-8) where a value may hold letters; a message shows a
// malformed sequence escaped, well-formed UTF-8 as it is.
TEST(TextReaders, MessagesEscapeMalformedUtf8) {
  EXPECT_EQ(sim_error("u\n1\n\xff\xfe\n"), "f.csv:3: column 'u': '\\xff\\xfe' is not a number");
  EXPECT_EQ(sim_error("u\n1\n\xc3\xa9\n"), "f.csv:3: column 'u': '\xc3\xa9' is not a number");
  EXPECT_EQ(config_error("[channel a]\nsensor = l\xff"
                         "dar\n"),
            "n.conf:2: key 'sensor': expected encoder, ultrasonic or dbc, got 'l\\xffdar'");
}

}  // namespace
