// Fuzz target: the candump log reader (qsmf::hal_host), what `qsmf-node --replay` reads.
//
// Input: byte 0 picks the entry point, the rest is text (any bytes):
//   0: parse_log_line on the whole text as one line
//   1: parse_frame on the whole text (the cansend form "123#DEADBEEF")
//   2+: LogReader over the text as a stream of lines
// Invariants:
//   - an error has a name and a column inside the line (at most one past its end);
//   - a parsed line holds a well-formed frame, its interface is 1..15 characters and its
//     microseconds are below 10^6; writing it back with format_log_line succeeds, and parsing
//     that output gives the same record (the writer's form is a fixed point: formatting again
//     gives the same text);
//   - parse_frame likewise round-trips through format_frame;
//   - LogReader reports line numbers that only grow, and an error with a non-empty description
//     that holds no raw control byte and names a refused non-ASCII or control byte escaped.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>

#include "byte_reader.hpp"
#include "fuzz_check.hpp"
#include "qsmf/hal/host/candump_log.hpp"
#include "qsmf/hal/host/text_escape.hpp"

namespace {

using namespace qsmf::hal;

bool same_frame(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.extended == b.extended && a.rtr == b.rtr && a.error == b.error &&
         a.fd == b.fd && (!a.fd || a.fd_flags == b.fd_flags) && a.len == b.len &&
         std::memcmp(a.data, b.data, a.len) == 0;
}

void check_error(const LogParse& p, size_t line_size) {
  FUZZ_CHECK(to_string(p.error) != nullptr && to_string(p.error)[0] != '\0', "unnamed error");
  FUZZ_CHECK(p.column <= line_size + 1, "error column %zu beyond a line of %zu", p.column,
             line_size);
}

void check_record(const LogRecord& r) {
  FUZZ_CHECK(is_well_formed(r.frame), "a parsed frame is not well formed");
  FUZZ_CHECK(r.micros < 1000000u, "micros %u", unsigned(r.micros));
  FUZZ_CHECK(!r.interface.empty() && r.interface.size() <= 15, "interface of %zu chars",
             r.interface.size());
  FUZZ_CHECK(r.direction == 0 || r.direction == 'R' || r.direction == 'T', "direction %d",
             r.direction);
  std::string text;
  FUZZ_CHECK(format_log_line(r, text), "format_log_line refused a parsed record");
  LogRecord again;
  const LogParse p2 = parse_log_line(text, again);
  FUZZ_CHECK(p2.ok(), "own output does not parse: %s at %zu in \"%s\"", to_string(p2.error),
             p2.column, text.c_str());
  FUZZ_CHECK(again.seconds == r.seconds && again.micros == r.micros &&
                 again.interface == r.interface && again.direction == r.direction &&
                 same_frame(again.frame, r.frame),
             "round trip changed the record: \"%s\"", text.c_str());
  std::string text2;
  FUZZ_CHECK(format_log_line(again, text2) && text2 == text, "formatting is not a fixed point");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t mode = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (mode == 0) {
    LogRecord r;
    const LogParse p = parse_log_line(text, r);
    if (p.ok())
      check_record(r);
    else
      check_error(p, text.size());
  } else if (mode == 1) {
    CanFrame f;
    const LogParse p = parse_frame(text, f);
    if (p.ok()) {
      FUZZ_CHECK(is_well_formed(f), "parse_frame gave a malformed frame");
      const std::string s = format_frame(f);
      CanFrame g;
      const LogParse p2 = parse_frame(s, g);
      FUZZ_CHECK(p2.ok() && same_frame(f, g), "frame round trip failed: \"%s\"", s.c_str());
    } else {
      check_error(p, text.size());
    }
  } else {
    std::istringstream in{std::string(text)};
    LogReader reader(in);
    LogRecord r;
    size_t last_line = 0;
    while (reader.next(r)) {
      FUZZ_CHECK(reader.line_number() > last_line, "line number did not advance");
      last_line = reader.line_number();
      check_record(r);
    }
    if (!reader.error().ok()) {
      const std::string d = reader.describe_error();
      FUZZ_CHECK(!d.empty(), "empty error description");
      FUZZ_CHECK(qsmf::hal::find_control_byte(d) == std::string::npos,
                 "raw control byte in the error description: %s", d.c_str());
      if (reader.error().error == LogError::non_ascii)
        FUZZ_CHECK(d.find("\\x") != std::string::npos, "the refused byte is not named: %s",
                   d.c_str());
      FUZZ_CHECK(reader.line_number() >= 1, "error without a line number");
    }
  }
  return 0;
}
