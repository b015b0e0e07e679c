// Fuzz target: the shared recording reader (qsmf/sim/recording.hpp) that qsmf-filter, qsmf-sim and
// qsmf-tune read their input with, qsmf-sim's CSV reader over it (read_csv_trace), and the
// escaping of untrusted text in messages (qsmf/hal/host/text_escape.hpp).
//
// Input: byte 0 picks the columns read_csv_trace is asked for (bits 0-1: input column, bit 2: a
//        truth column); the rest is the CSV text.
// Invariants:
//   - read_csv_trace returns a trace of at least two samples whose t, u (and truth) have one
//     entry per data line, or throws std::exception whose message starts with "fuzz.csv:", holds
//     no raw control byte, and names a line of the text; text with a control byte in any line
//     (other than a CRLF's '\r') never gives a trace;
//   - per line: csv_fields has one field more than the line has commas, csv_field(i) is field i,
//     csv_field_index_at(pos) counts the commas before pos, and every field is trimmed;
//   - find_control_byte finds the first byte a plain scan finds;
//   - escape_text holds no control byte (tab included), and unescaping it ("\\" and "\xhh")
//     gives the text back;
//   - a field read_double accepts is one number: a finite value round-trips through
//     append_number bit for bit (and read_float's through the float append_number).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/sim/recording.hpp"
#include "qsmf/sim/trace.hpp"

namespace {

using namespace qsmf::sim;
using qsmf::hal::escape_text;
using qsmf::hal::find_control_byte;
using qsmf::hal::is_control_byte;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// The inverse of escape_text, or "<bad escape>" if e is not something escape_text writes.
std::string unescape(std::string_view e) {
  std::string s;
  for (size_t i = 0; i < e.size(); ++i) {
    if (e[i] != '\\') {
      s.push_back(e[i]);
      continue;
    }
    if (i + 1 < e.size() && e[i + 1] == '\\') {
      s.push_back('\\');
      ++i;
    } else if (i + 3 < e.size() && e[i + 1] == 'x' && hex_value(e[i + 2]) >= 0 &&
               hex_value(e[i + 3]) >= 0) {
      s.push_back(char(hex_value(e[i + 2]) * 16 + hex_value(e[i + 3])));
      i += 3;
    } else {
      return "<bad escape>";
    }
  }
  return s;
}

void check_escape(std::string_view s) {
  const std::string e = escape_text(s);
  FUZZ_CHECK(find_control_byte(e) == std::string_view::npos && e.find('\t') == std::string::npos,
             "escape_text left a control byte");
  FUZZ_CHECK(unescape(e) == s, "escape_text does not read back: %s", e.c_str());
}

size_t count_lines(std::string_view t) {
  size_t n = 1;
  for (char c : t) n += c == '\n';
  return n;
}

void check_line(std::string_view line) {
  size_t naive = std::string_view::npos;
  for (size_t i = 0; i < line.size() && naive == std::string_view::npos; ++i)
    if (is_control_byte(static_cast<unsigned char>(line[i]))) naive = i;
  FUZZ_CHECK(find_control_byte(line) == naive, "find_control_byte disagrees with a plain scan");
  size_t commas = 0;
  for (char c : line) commas += c == ',';
  const auto fields = csv_fields(line);
  FUZZ_CHECK(fields.size() == commas + 1, "%zu fields for %zu commas", fields.size(), commas);
  for (size_t i = 0; i < fields.size(); ++i) {
    // csv_field(i) walks the line: check the first 16 and the last (quadratic otherwise).
    if (i < 16 || i + 1 == fields.size()) {
      const auto f = csv_field(line, i);
      FUZZ_CHECK(f && *f == fields[i], "csv_field(%zu) differs from csv_fields", i);
    }
    const std::string_view f = fields[i];
    FUZZ_CHECK(trim_blanks(f) == f, "field %zu is not trimmed", i);
    if (const auto x = read_double(f); x && std::isfinite(*x)) {
      std::string s;
      append_number(s, *x);
      const auto y = read_double(s);
      FUZZ_CHECK(y && std::memcmp(&*x, &*y, sizeof *x) == 0, "%%.17g does not round-trip %s",
                 s.c_str());
    }
    if (const auto x = read_float(f); x && std::isfinite(*x)) {
      std::string s;
      append_number(s, *x);
      const auto y = read_float(s);
      FUZZ_CHECK(y && std::memcmp(&*x, &*y, sizeof *x) == 0, "%%.9g does not round-trip %s",
                 s.c_str());
    }
  }
  FUZZ_CHECK(!csv_field(line, fields.size()), "a field past the last one");
  // csv_field_index_at(pos) at the first 64 positions and around every comma of the first 64.
  size_t before = 0;  // commas before pos
  for (size_t pos = 0; pos < line.size(); ++pos) {
    const bool near_comma = line[pos] == ',' || (pos + 1 < line.size() && line[pos + 1] == ',');
    if (pos < 64 || (near_comma && before < 64))
      FUZZ_CHECK(csv_field_index_at(line, pos) == before, "csv_field_index_at(%zu)", pos);
    before += line[pos] == ',';
  }
  check_escape(line);
}

// "fuzz.csv:12:..." -> 12, or 0 if the message has no line number there.
size_t line_of(const std::string& err) {
  const std::string file = "fuzz.csv:";
  if (err.rfind(file, 0) != 0) return 0;
  size_t n = 0, i = file.size();
  for (; i < err.size() && err[i] >= '0' && err[i] <= '9'; ++i) n = n * 10 + size_t(err[i] - '0');
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  bool has_control = false;
  size_t data_lines = 0;
  for (std::string_view rest = text; !rest.empty();) {
    const size_t nl = rest.find('\n');
    const std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    check_line(line);
    has_control = has_control || find_control_byte(line_body(line)) != std::string_view::npos;
    if (!trim_blanks(line_body(line)).empty()) ++data_lines;
  }
  static const char* const inputs[] = {"", "u", "pos", "t"};
  const std::string column = inputs[data[0] & 3u];
  const std::string truth = (data[0] & 4u) ? "truth" : "";
  std::istringstream in(text);
  try {
    const Trace tr = read_csv_trace(in, "fuzz.csv", 0.001, column, truth);
    FUZZ_CHECK(!has_control, "a text with a control byte gave a trace");
    FUZZ_CHECK(tr.size() >= 2 && tr.t.size() == tr.size(), "trace of %zu samples, %zu times",
               tr.size(), tr.t.size());
    FUZZ_CHECK(tr.size() <= data_lines, "%zu samples from %zu non-blank lines", tr.size(),
               data_lines);
    FUZZ_CHECK(truth.empty() ? tr.truth.empty() : tr.truth.size() == tr.size(),
               "truth of %zu samples", tr.truth.size());
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    FUZZ_CHECK(msg.rfind("fuzz.csv:", 0) == 0, "message does not name the file: %s", msg.c_str());
    FUZZ_CHECK(find_control_byte(msg) == std::string::npos, "raw control byte in: %s", msg.c_str());
    FUZZ_CHECK(line_of(msg) <= count_lines(text), "names line %zu of %zu: %s", line_of(msg),
               count_lines(text), msg.c_str());
  }
  return 0;
}
