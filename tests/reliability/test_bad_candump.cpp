// Bad-input table: candump log lines, as `qsmf-node --replay` reads them. Each row is one line
// and the LogError it must produce (or none); the reader then names the line number and the
// column. Rows cover truncation at every position of a valid line, odd hex digits, over-long
// data and lines, and non-ASCII / control bytes.
#include <gtest/gtest.h>

#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "qsmf/hal/host/candump_log.hpp"

namespace {

using qsmf::hal::LogError;

struct LineRow {
  std::string name;
  std::string line;
  LogError want;
};
// gtest prints a row by its name (in ctest names and failure messages).
inline void PrintTo(const LineRow& r, std::ostream* os) { *os << r.name; }

const std::string good = "(1436509053.650713) vcan0 123#DEADBEEF";

// What a prefix of `good` must give: it is itself valid when it ends after the '#' with an even
// number of data digits; otherwise the first thing missing names the error.
LogError truncated_error(size_t n) {
  const std::string p = good.substr(0, n);
  if (n == 0) return LogError::empty_line;
  if (n == 1) return LogError::bad_seconds;         // "(" and no digit
  if (n <= 11) return LogError::no_fraction_dot;    // "(1" .. "(1436509053": no '.'
  if (n <= 17) return LogError::bad_fraction;       // fewer than 6 fraction digits
  if (n == 18) return LogError::no_close_paren;     // six digits, no ')'
  if (n <= 20) return LogError::missing_interface;  // "(...)" or "(...) "
  if (n <= 26) return LogError::missing_frame;      // "(...) v" .. "(...) vcan0 "
  if (n <= 29) return LogError::bad_id_length;      // "1", "12", "123" without '#'
  const size_t digits = n - 30;                     // data digits after "123#"
  return digits % 2 == 0 ? LogError::none : LogError::odd_hex_digits;
}

std::vector<LineRow> line_rows() {
  std::vector<LineRow> rows;
  rows.push_back({"valid", good, LogError::none});
  for (size_t n = 0; n < good.size(); ++n)
    rows.push_back({"truncated_to_" + std::to_string(n), good.substr(0, n), truncated_error(n)});
  // Odd hex digits, in each position of the data.
  rows.push_back({"odd_digits_1", "(1436509053.650713) vcan0 123#A", LogError::odd_hex_digits});
  rows.push_back({"odd_digits_3", "(1436509053.650713) vcan0 123#ABC", LogError::odd_hex_digits});
  rows.push_back(
      {"odd_digits_15", "(1436509053.650713) vcan0 123#112233445566778", LogError::odd_hex_digits});
  rows.push_back(
      {"odd_digits_dotted", "(1436509053.650713) vcan0 123#11.22.3", LogError::odd_hex_digits});
  rows.push_back(
      {"dot_inside_a_byte", "(1436509053.650713) vcan0 123#11.2.33", LogError::bad_hex_digit});
  rows.push_back(
      {"odd_digits_fd", "(1436509053.650713) vcan0 123##1ABC", LogError::odd_hex_digits});
  // Over-long.
  rows.push_back({"classical_9_bytes", "(1436509053.650713) vcan0 123#112233445566778899",
                  LogError::data_too_long});
  rows.push_back({"fd_65_bytes", "(1436509053.650713) vcan0 123##0" + std::string(130, 'A'),
                  LogError::data_too_long});
  rows.push_back({"fd_9_bytes_not_a_dlc", "(1436509053.650713) vcan0 123##0" + std::string(18, 'A'),
                  LogError::bad_fd_length});
  rows.push_back(
      {"id_9_digits", "(1436509053.650713) vcan0 123456789#00", LogError::bad_id_length});
  rows.push_back(
      {"seconds_21_digits", "(123456789012345678901.650713) vcan0 123#00", LogError::bad_seconds});
  rows.push_back(
      {"fraction_7_digits", "(1436509053.6507130) vcan0 123#00", LogError::bad_fraction});
  rows.push_back({"interface_16_chars", "(1436509053.650713) abcdefghijklmnop 123#00",
                  LogError::interface_too_long});
  rows.push_back({"line_of_100k_chars", "(1436509053.650713) vcan0 123#" + std::string(100000, '0'),
                  LogError::data_too_long});
  rows.push_back(
      {"trailing_garbage", "(1436509053.650713) vcan0 123#00 R more", LogError::trailing_garbage});
  // Non-ASCII and control bytes, in the timestamp, the interface, the frame.
  rows.push_back(
      {"utf8_in_interface", "(1436509053.650713) vcan\xc3\xa9 123#00", LogError::non_ascii});
  rows.push_back({"latin1_in_data", "(1436509053.650713) vcan0 123#0\xe9", LogError::non_ascii});
  rows.push_back({"byte_0x80", "(1436509053.650713) vcan0 123#\x80", LogError::non_ascii});
  rows.push_back({"byte_0xff_first", "\xff(1436509053.650713) vcan0 123#00", LogError::non_ascii});
  rows.push_back({"nul_byte", std::string("(1436509053.650713) vcan0 123#00\0", 34) + "11",
                  LogError::non_ascii});
  rows.push_back({"control_0x01",
                  "(1436509053.650713) vcan0 123#\x01"
                  "00",
                  LogError::non_ascii});
  rows.push_back({"bell_in_timestamp", "(14365\a09053.650713) vcan0 123#00", LogError::non_ascii});
  rows.push_back({"del_0x7f_in_data", "(1436509053.650713) vcan0 123#00\x7f", LogError::non_ascii});
  rows.push_back({"del_0x7f_in_interface",
                  "(1436509053.650713) vc\x7f"
                  "an0 123#00",
                  LogError::non_ascii});
  rows.push_back({"tab_separators_are_fine", "(1436509053.650713)\tvcan0\t123#00", LogError::none});
  // Structure.
  rows.push_back(
      {"id_out_of_range_11bit", "(1436509053.650713) vcan0 800#00", LogError::id_out_of_range});
  rows.push_back({"id_out_of_range_29bit", "(1436509053.650713) vcan0 40000000#00",
                  LogError::id_out_of_range});
  rows.push_back({"hex_g_in_data", "(1436509053.650713) vcan0 123#0G", LogError::bad_hex_digit});
  rows.push_back({"rtr_dlc_9", "(1436509053.650713) vcan0 123#R9", LogError::bad_rtr});
  rows.push_back({"fd_flags_missing", "(1436509053.650713) vcan0 123##", LogError::bad_fd_flags});
  rows.push_back({"direction_x", "(1436509053.650713) vcan0 123#00 X", LogError::bad_direction});
  rows.push_back({"crlf_is_fine", good + "\r\n", LogError::none});
  return rows;
}

class BadCandumpLines : public ::testing::TestWithParam<LineRow> {};

TEST_P(BadCandumpLines, ParseAnswersAsTheTableSays) {
  const LineRow& row = GetParam();
  qsmf::hal::LogRecord rec;
  const qsmf::hal::LogParse p = qsmf::hal::parse_log_line(row.line, rec);
  EXPECT_EQ(int(p.error), int(row.want))
      << row.name << ": got \"" << qsmf::hal::to_string(p.error) << "\" at column " << p.column
      << ", want \"" << qsmf::hal::to_string(row.want) << "\"";
  EXPECT_LE(p.column, row.line.size() + 1) << row.name;
}

// In a log, the same line is reported with its line number, and nothing after it is read.
TEST_P(BadCandumpLines, ReaderNamesTheLine) {
  const LineRow& row = GetParam();
  if (row.want == LogError::none || row.want == LogError::empty_line) return;  // skipped lines
  std::istringstream in(good + "\n# comment\n" + good + "\n" + row.line + "\n" + good + "\n");
  qsmf::hal::LogReader reader(in);
  qsmf::hal::LogRecord rec;
  int frames = 0;
  while (reader.next(rec)) ++frames;
  EXPECT_EQ(frames, 2) << row.name;
  ASSERT_FALSE(reader.error().ok()) << row.name;
  EXPECT_EQ(reader.line_number(), 4u) << row.name;
  const std::string d = reader.describe_error();
  EXPECT_EQ(d.rfind("line 4, column ", 0), 0u) << d;
  EXPECT_NE(d.find(qsmf::hal::to_string(row.want)), std::string::npos) << d;
}

INSTANTIATE_TEST_SUITE_P(Table, BadCandumpLines, ::testing::ValuesIn(line_rows()),
                         [](const auto& i) { return i.param.name; });

}  // namespace
