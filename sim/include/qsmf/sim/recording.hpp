#pragma once
// Recordings: a signal as text, one sample per line or in comma-separated columns. One reader for
// qsmf-filter, qsmf-sim and qsmf-tune, so that every tool takes and refuses the same text:
//   - a line ends at '\n'; one '\r' before it (a CRLF file) is not part of the line (line_body);
//   - a line holds no control byte (0x00-0x1F but tab, and 0x7F): find_control_byte in
//     qsmf/hal/host/text_escape.hpp; the tools refuse such a line naming its line and column;
//   - blanks (space, tab) around a line or a field are ignored; a blank line holds no sample
//     (a line of form feeds is refused, not blank: FF is a control byte);
//   - fields are separated by commas (no quoted commas); one pair of double quotes around a
//     field is removed, with the blanks inside it;
//   - a number is the whole field, as strtod reads it in the "C" locale (read_double).
// Nothing here throws or prints: each tool words its own messages, quoting the offending text
// through qsmf::hal::escape_text.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace qsmf::sim {

// ---- lines and fields -------------------------------------------------------------------------

// The line without a final '\r' (std::getline has taken the '\n' already).
std::string_view line_body(std::string_view line);

// s without blanks (space, tab) at either end. Other whitespace (CR, LF, FF, VT) is a control
// byte: a tool refuses it before it trims, so it is never trimmed away unseen.
std::string_view trim_blanks(std::string_view s);

// Every field of a line, trimmed and unquoted; a line always has at least one (maybe empty).
std::vector<std::string_view> csv_fields(std::string_view line);

// Field `index` (0-based) of a line, trimmed and unquoted; nullopt if the line has fewer fields.
std::optional<std::string_view> csv_field(std::string_view line, std::size_t index);

// The 0-based index of the field that holds byte `pos` of the line (the commas before it).
std::size_t csv_field_index_at(std::string_view line, std::size_t pos);

// A column given as text: a number from 1 if it is all digits (at most 9), else a header name.
bool is_column_number(std::string_view s);
std::size_t column_number(std::string_view s);  // is_column_number(s) must hold

// The 0-based index of the first header field equal to name, or nullopt.
std::optional<std::size_t> find_column(std::string_view header, std::string_view name);

// ---- numbers ----------------------------------------------------------------------------------

// A whole field as a double / float: nullopt unless the field (already trimmed) is one number and
// nothing else ("1.2.3", "5abc", " 1" fail). "nan", "inf", "infinity" (any case, optional sign)
// read as NaN / Inf, so that a filter can refuse them; a value beyond the type's range reads as
// +-Inf and one below its smallest subnormal as 0, as strtod gives them. float is rounded once,
// straight from the decimal (strtof), as a float literal in firmware would be.
std::optional<double> read_double(std::string_view field);
std::optional<float> read_float(std::string_view field);

// ---- times ------------------------------------------------------------------------------------

enum class TimeUnit : unsigned char { s, ms };

// A time stamp in seconds: a finite number in `unit` ("12.5", "24364"), or a clock time
// [h]h:mm:ss[.fff] or mm:ss[.fff] (seconds since midnight; minutes and seconds below 60; the unit
// does not apply), as an Arduino or ESP32 logger writes them ("22:58:21.896"). nullopt otherwise.
std::optional<double> read_time(std::string_view field, TimeUnit unit);
// Whether the field is written as a clock time (holds a ':').
bool is_clock_time(std::string_view field);

// Writing numbers so that reading them back gives the same bits: %.17g for double, %.9g for float.
void append_number(std::string& out, double x);
void append_number(std::string& out, float x);

// The exact decimal value of raw / 2^frac (every such value has a finite decimal expansion of at
// most frac digits), e.g. raw 1, frac 16 -> "0.0000152587890625". frac must be in [0, 31].
void append_fixed(std::string& out, int64_t raw, int frac);

}  // namespace qsmf::sim
