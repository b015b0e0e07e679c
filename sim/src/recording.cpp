// Recordings as text: see recording.hpp for the rules.
#include "qsmf/sim/recording.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace qsmf::sim {

std::string_view line_body(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::string_view trim_blanks(std::string_view s) {
  constexpr std::string_view blank = " \t";
  const std::size_t b = s.find_first_not_of(blank);
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(blank);
  return s.substr(b, e - b + 1);
}

namespace {

std::string_view unquote(std::string_view f) {
  f = trim_blanks(f);
  if (f.size() >= 2 && f.front() == '"' && f.back() == '"')
    f = trim_blanks(f.substr(1, f.size() - 2));
  return f;
}

// Calls fn(index, field) for each field; stops early when fn returns true. Returns the index
// where it stopped, or the number of fields.
template <class Fn> std::size_t for_each_field(std::string_view line, Fn fn) {
  std::size_t index = 0;
  for (;;) {
    const std::size_t comma = line.find(',');
    if (fn(index, unquote(line.substr(0, comma)))) return index;
    ++index;
    if (comma == std::string_view::npos) return index;
    line.remove_prefix(comma + 1);
  }
}

// strtod skips leading whitespace and reads the longest prefix that is a number; both would let
// a malformed field pass, so the field must not start with a blank and the parse must consume
// it completely.
template <class R, class Parse> std::optional<R> parse_whole(std::string_view field, Parse parse) {
  if (field.empty()) return std::nullopt;
  const unsigned char first = static_cast<unsigned char>(field.front());
  if (first == ' ' || first == '\t' || first == '\n' || first == '\r' || first == '\f' ||
      first == '\v')
    return std::nullopt;
  const std::string text(field);  // strtod needs a terminated string
  char* end = nullptr;
  errno = 0;
  const R value = parse(text.c_str(), &end);
  // ERANGE is not an error here: an overflow gives +-Inf (which a filter then refuses, as it
  // would refuse "inf"), an underflow gives the nearest subnormal or zero. A NUL inside the
  // field stops strtod before the end, so it fails here too.
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::vector<std::string_view> csv_fields(std::string_view line) {
  std::vector<std::string_view> out;
  for_each_field(line, [&](std::size_t, std::string_view f) {
    out.push_back(f);
    return false;
  });
  return out;
}

std::optional<std::string_view> csv_field(std::string_view line, std::size_t index) {
  std::optional<std::string_view> field;
  for_each_field(line, [&](std::size_t i, std::string_view f) {
    if (i != index) return false;
    field = f;
    return true;
  });
  return field;
}

std::size_t csv_field_index_at(std::string_view line, std::size_t pos) {
  std::size_t index = 0;
  for (std::size_t i = 0; i < pos && i < line.size(); ++i) index += line[i] == ',';
  return index;
}

bool is_column_number(std::string_view s) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

std::size_t column_number(std::string_view s) {
  std::size_t n = 0;
  for (char c : s) n = n * 10 + static_cast<std::size_t>(c - '0');
  return n;
}

std::optional<std::size_t> find_column(std::string_view header, std::string_view name) {
  std::optional<std::size_t> at;
  for_each_field(header, [&](std::size_t i, std::string_view f) {
    if (f != name) return false;
    at = i;
    return true;
  });
  return at;
}

std::optional<double> read_double(std::string_view field) {
  return parse_whole<double>(field, [](const char* s, char** e) { return std::strtod(s, e); });
}

std::optional<float> read_float(std::string_view field) {
  return parse_whole<float>(field, [](const char* s, char** e) { return std::strtof(s, e); });
}

bool is_clock_time(std::string_view field) { return field.find(':') != std::string_view::npos; }

std::optional<double> read_time(std::string_view field, TimeUnit unit) {
  if (!is_clock_time(field)) {
    const std::optional<double> x = read_double(field);
    if (!x || !std::isfinite(*x)) return std::nullopt;
    return unit == TimeUnit::ms ? *x / 1000 : *x;
  }
  // [h]h:mm:ss[.fff] or mm:ss[.fff]: two or three parts, every one but the last whole digits.
  std::vector<std::string_view> parts;
  for (std::size_t b = 0;;) {
    const std::size_t e = field.find(':', b);
    parts.push_back(field.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  if (parts.size() < 2 || parts.size() > 3) return std::nullopt;
  double total = 0;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string_view p = parts[i];
    if (p.empty() || p.size() > 2 + (i == 0 ? 4 : 0)) return std::nullopt;
    double v = 0;
    for (char c : p) {
      if (c < '0' || c > '9') return std::nullopt;
      v = v * 10 + (c - '0');
    }
    if (i > 0 && v >= 60) return std::nullopt;  // minutes
    total = total * 60 + v;
  }
  const std::string_view sec = parts.back();
  // Seconds: two digits and an optional fraction, below 60.
  if (sec.size() < 2 || sec[0] < '0' || sec[0] > '9' || sec[1] < '0' || sec[1] > '9' ||
      (sec.size() > 2 && sec[2] != '.'))
    return std::nullopt;
  for (std::size_t i = 3; i < sec.size(); ++i)
    if (sec[i] < '0' || sec[i] > '9') return std::nullopt;
  const std::optional<double> s = read_double(sec);
  if (!s || !(*s < 60)) return std::nullopt;
  return total * 60 + *s;
}

void append_number(std::string& out, double x) {
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", x);
  out.append(buf, static_cast<std::size_t>(n));
}

void append_number(std::string& out, float x) {
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
  out.append(buf, static_cast<std::size_t>(n));
}

void append_fixed(std::string& out, int64_t raw, int frac) {
  const bool negative = raw < 0;
  // |raw| of an int64 beyond int32 range never occurs (raw comes from a <= 32-bit sample), but
  // the unsigned negation is defined for every value anyway.
  const uint64_t magnitude =
      negative ? 0u - static_cast<uint64_t>(raw) : static_cast<uint64_t>(raw);
  const uint64_t mask = (uint64_t{1} << frac) - 1u;
  uint64_t fraction = magnitude & mask;
  if (negative) out.push_back('-');
  out += std::to_string(magnitude >> frac);
  if (fraction == 0) return;
  out.push_back('.');
  // Each digit: multiply the fraction by 10 and take what crosses the binary point. fraction <
  // 2^31, so fraction * 10 < 2^35 cannot overflow; the expansion ends after at most frac digits.
  while (fraction != 0) {
    fraction *= 10u;
    out.push_back(static_cast<char>('0' + (fraction >> frac)));
    fraction &= mask;
  }
}

}  // namespace qsmf::sim
