#pragma once
// Host only (hosted C++): the candump log format that `candump -l` writes and `canplayer` reads,
//   (1436509053.650713) vcan0 123#DEADBEEF
// one frame per line: "(seconds.microseconds) interface frame", the frame as can-utils prints it:
//   123#DEADBEEF            11-bit identifier (3 hex digits), classical CAN, 0..8 data bytes
//   12345678#11             29-bit identifier (8 hex digits)
//   123#R  123#R5           remote frame, optional DLC digit
//   123##1DEADBEEF          CAN FD: "##", one hex digit of flags (BRS = 1, ESI = 2), 0..64 bytes
//   20000004#0004000000000000  error frame: 8 digits with CAN_ERR_FLAG (0x20000000) set
// The writer emits exactly candump's form: 10-digit zero-padded seconds, 6-digit fraction,
// upper-case hex, no separators.
//
// The reader accepts what canplayer (can-utils 2020.11 parse_canframe) accepts, with these
// exceptions, where it refuses instead of guessing (each with its own error):
//   - data beyond 8 (classical) or 64 (FD) bytes: canplayer silently drops the excess;
//   - a CAN FD payload whose length is not a DLC length (9, 10, 13, ...): canplayer sends it;
//   - a 3-digit identifier above 0x7FF, or an 8-digit one above 0x1FFFFFFF that is not an error
//     frame: canplayer folds the excess bits into the flags;
//   - an RTR DLC digit above 8, or anything after it: canplayer ignores them.
// Like canplayer it accepts lower-case hex and one '.' before each data byte, and, like python-can
// and log2asc, an optional fourth field "R" or "T" (receive/transmit direction).
#include <stdint.h>

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>

#include "qsmf/hal/can_frame.hpp"

namespace qsmf::hal {

enum class LogError : uint8_t {
  none = 0,
  empty_line,
  non_ascii,           // a byte >= 0x80 or a control character
  no_open_paren,       // the line does not start with '('
  bad_seconds,         // missing, non-digit or too large seconds
  no_fraction_dot,     // no '.' after the seconds
  bad_fraction,        // the fraction is not exactly 6 decimal digits
  no_close_paren,      // no ')' after the fraction
  missing_interface,   // no interface name after the timestamp
  interface_too_long,  // 16 characters or more (IFNAMSIZ)
  missing_frame,       // no frame after the interface
  bad_id_length,       // the identifier is neither 3 nor 8 hex digits before '#'
  bad_id_digit,        // a non-hex character in the identifier
  id_out_of_range,     // 3 digits above 0x7FF, or 8 digits above 0x1FFFFFFF (not an error frame)
  bad_fd_flags,        // "##" not followed by one hex digit
  bad_rtr,         // RTR with a DLC above 8, with trailing characters, on CAN FD or an error frame
  bad_hex_digit,   // a non-hex character in the data
  odd_hex_digits,  // a data byte with only one hex digit
  data_too_long,   // more than 8 (classical) / 64 (FD) data bytes
  bad_fd_length,   // CAN FD payload length not one of 0..8, 12, 16, 20, 24, 32, 48, 64
  bad_direction,   // a fourth field other than "R" or "T"
  trailing_garbage,  // more fields after the frame
};

const char* to_string(LogError e);

struct LogRecord {
  uint64_t seconds = 0;
  uint32_t micros = 0;    // 0..999999
  std::string interface;  // e.g. "vcan0"
  CanFrame frame{};
  char direction = 0;  // 'R', 'T', or 0 when the line has no direction field
};

struct LogParse {
  LogError error = LogError::none;
  size_t column = 0;  // 0-based position in the line where the problem was found
  constexpr bool ok() const { return error == LogError::none; }
};

// Parse one line (a trailing "\n" or "\r\n" is allowed). out is written only on success.
LogParse parse_log_line(std::string_view line, LogRecord& out);

// The frame part alone, "123#DEADBEEF", as cansend takes it.
LogParse parse_frame(std::string_view text, CanFrame& out);

// "(0000000001.000002) vcan0 123#DEADBEEF" with no newline. The frame must be well formed
// (is_well_formed); a malformed one is written as far as it can be and the result is false.
bool format_log_line(const LogRecord& r, std::string& out);
std::string format_log_line(uint64_t seconds, uint32_t micros, std::string_view interface,
                            const CanFrame& f);
std::string format_frame(const CanFrame& f);

// Reads a whole log: skips empty lines and lines starting with '#' (comments); any other line
// that does not parse is an error with its line number (1-based).
class LogReader {
 public:
  explicit LogReader(std::istream& in) : in_(in) {}
  // true: rec holds the next frame. false: end of input (error().ok()) or an error.
  bool next(LogRecord& rec);
  LogParse error() const { return err_; }
  size_t line_number() const { return line_no_; }
  // "line 12, column 5: odd number of hex digits in the data", for messages; a non-ASCII or
  // control byte is named escaped: "line 3, column 34: non-ASCII or control character \x00".
  std::string describe_error() const;

 private:
  std::istream& in_;
  std::string line_;
  LogParse err_{};
  size_t line_no_ = 0;
};

class LogWriter {
 public:
  explicit LogWriter(std::ostream& out) : out_(out) {}
  // Writes one line with '\n'; false if the frame is malformed or the stream failed.
  bool write(const LogRecord& r);
  // Allocates nothing once its buffer has grown to a line's size (from the second line on).
  bool write(uint64_t seconds, uint32_t micros, std::string_view interface, const CanFrame& f,
             char direction = 0);
  // Nanoseconds since the epoch (e.g. SO_TIMESTAMPNS) to the log's seconds and microseconds,
  // truncated as candump does with its microsecond timeval.
  static constexpr void split_ns(uint64_t ns, uint64_t& seconds, uint32_t& micros) {
    seconds = ns / 1000000000u;
    micros = uint32_t((ns % 1000000000u) / 1000u);
  }

 private:
  std::ostream& out_;
  std::string buf_;
};

}  // namespace qsmf::hal
