// candump log lines: see candump_log.hpp for the grammar and where we are stricter than canplayer.
#include "qsmf/hal/host/candump_log.hpp"

#include <istream>
#include <ostream>

#include "qsmf/hal/host/text_escape.hpp"

namespace qsmf::hal {

const char* to_string(LogError e) {
  switch (e) {
    case LogError::none: return "ok";
    case LogError::empty_line: return "empty line";
    case LogError::non_ascii: return "non-ASCII or control character";
    case LogError::no_open_paren: return "line does not start with '(' (timestamp expected)";
    case LogError::bad_seconds: return "timestamp seconds missing, not decimal or too large";
    case LogError::no_fraction_dot: return "timestamp has no '.' after the seconds";
    case LogError::bad_fraction: return "timestamp fraction must be exactly 6 decimal digits";
    case LogError::no_close_paren: return "timestamp not closed by ')'";
    case LogError::missing_interface: return "interface name missing after the timestamp";
    case LogError::interface_too_long: return "interface name longer than 15 characters";
    case LogError::missing_frame: return "frame missing after the interface name";
    case LogError::bad_id_length:
      return "identifier must be 3 (11-bit) or 8 (29-bit) hex digits before '#'";
    case LogError::bad_id_digit: return "non-hex character in the identifier";
    case LogError::id_out_of_range:
      return "identifier out of range (11-bit > 0x7FF or 29-bit > 0x1FFFFFFF)";
    case LogError::bad_fd_flags: return "CAN FD '##' must be followed by one hex digit of flags";
    case LogError::bad_rtr:
      return "remote frame: DLC digit above 8, trailing characters, or on FD/error frame";
    case LogError::bad_hex_digit: return "non-hex character in the data";
    case LogError::odd_hex_digits: return "odd number of hex digits in the data";
    case LogError::data_too_long:
      return "more data bytes than the frame type allows (8 classical, 64 FD)";
    case LogError::bad_fd_length: return "CAN FD length must be 0..8, 12, 16, 20, 24, 32, 48 or 64";
    case LogError::bad_direction: return "direction field must be R or T";
    case LogError::trailing_garbage: return "unexpected text after the frame";
  }
  return "unknown log error";
}

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

LogParse fail(LogError e, size_t col) { return LogParse{e, col}; }

// Frame text (no spaces). base is the column of text[0] in the line, for error positions.
LogParse parse_frame_at(std::string_view s, size_t base, CanFrame& out) {
  CanFrame f{};
  const size_t hash = s.find('#');
  if (hash == std::string_view::npos || (hash != 3 && hash != 8)) {
    for (size_t i = 0; i < s.size() && i < 9 && s[i] != '#'; ++i)
      if (hex_value(s[i]) < 0) return fail(LogError::bad_id_digit, base + i);
    return fail(LogError::bad_id_length, base);
  }
  uint32_t id = 0;
  for (size_t i = 0; i < hash; ++i) {
    const int v = hex_value(s[i]);
    if (v < 0) return fail(LogError::bad_id_digit, base + i);
    id = (id << 4) | uint32_t(v);
  }
  if (hash == 3) {
    if (id > sff_mask) return fail(LogError::id_out_of_range, base);
    f.id = id;
  } else if ((id & err_flag) != 0) {
    if (id > (err_flag | eff_mask)) return fail(LogError::id_out_of_range, base);
    f.error = true;
    f.id = id & eff_mask;
  } else {
    if (id > eff_mask) return fail(LogError::id_out_of_range, base);
    f.id = id;
    f.extended = true;
  }
  size_t i = hash + 1;
  size_t max_len = can_max_len;
  if (i < s.size() && (s[i] == 'R' || s[i] == 'r')) {
    if (f.error) return fail(LogError::bad_rtr, base + i);
    f.rtr = true;
    ++i;
    if (i < s.size()) {
      const int v = hex_value(s[i]);
      if (v < 0 || v > 8 || i + 1 != s.size()) return fail(LogError::bad_rtr, base + i);
      f.len = uint8_t(v);
    }
    out = f;
    return {};
  }
  if (i < s.size() && s[i] == '#') {
    if (f.error) return fail(LogError::bad_fd_flags, base + i);
    f.fd = true;
    max_len = canfd_max_len;
    ++i;
    if (i >= s.size() || hex_value(s[i]) < 0) return fail(LogError::bad_fd_flags, base + i);
    f.fd_flags = uint8_t(hex_value(s[i]));
    ++i;
    if (i < s.size() && (s[i] == 'R' || s[i] == 'r')) return fail(LogError::bad_rtr, base + i);
  }
  size_t n = 0;
  while (i < s.size()) {
    if (s[i] == '.') {  // can-utils: one optional separator before each byte
      ++i;
      if (i >= s.size()) break;
    }
    const int hi = hex_value(s[i]);
    if (hi < 0) return fail(LogError::bad_hex_digit, base + i);
    if (i + 1 >= s.size()) return fail(LogError::odd_hex_digits, base + i);
    const int lo = hex_value(s[i + 1]);
    if (lo < 0) return fail(LogError::bad_hex_digit, base + i + 1);
    if (n >= max_len) return fail(LogError::data_too_long, base + i);
    f.data[n++] = uint8_t((hi << 4) | lo);
    i += 2;
  }
  f.len = uint8_t(n);
  if (f.fd && !is_fd_len(f.len)) return fail(LogError::bad_fd_length, base + hash);
  out = f;
  return {};
}

char hex_digit(unsigned v) { return "0123456789ABCDEF"[v & 0xFu]; }

void put_hex(std::string& o, uint32_t v, int digits) {
  for (int d = digits - 1; d >= 0; --d) o.push_back(hex_digit(v >> (4 * d)));
}

}  // namespace

LogParse parse_frame(std::string_view text, CanFrame& out) {
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x7F || c < 0x20) return fail(LogError::non_ascii, i);
  }
  if (text.empty()) return fail(LogError::missing_frame, 0);
  return parse_frame_at(text, 0, out);
}

LogParse parse_log_line(std::string_view line, LogRecord& out) {
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.empty()) return fail(LogError::empty_line, 0);
  for (size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (c >= 0x7F || (c < 0x20 && c != '\t')) return fail(LogError::non_ascii, i);
  }
  if (line[0] != '(') return fail(LogError::no_open_paren, 0);
  size_t i = 1;
  uint64_t sec = 0;
  const size_t sec_start = i;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    const uint64_t d = uint64_t(line[i] - '0');
    if (sec > (UINT64_MAX - d) / 10u) return fail(LogError::bad_seconds, i);
    sec = sec * 10u + d;
    ++i;
  }
  if (i == sec_start) return fail(LogError::bad_seconds, i);
  if (i >= line.size() || line[i] != '.') return fail(LogError::no_fraction_dot, i);
  ++i;
  uint32_t usec = 0;
  const size_t frac_start = i;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    if (i - frac_start >= 6) return fail(LogError::bad_fraction, frac_start);
    usec = usec * 10u + uint32_t(line[i] - '0');
    ++i;
  }
  if (i - frac_start != 6) return fail(LogError::bad_fraction, frac_start);
  if (i >= line.size() || line[i] != ')') return fail(LogError::no_close_paren, i);
  ++i;
  // Fields separated by blanks, as canplayer's sscanf("%s") splits them.
  std::string_view fields[4];
  size_t cols[4] = {};
  size_t nf = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size()) break;
    const size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (nf == 4) return fail(LogError::trailing_garbage, start);
    cols[nf] = start;
    fields[nf++] = line.substr(start, i - start);
  }
  if (nf < 1) return fail(LogError::missing_interface, line.size());
  if (fields[0].size() >= 16) return fail(LogError::interface_too_long, cols[0]);
  if (nf < 2) return fail(LogError::missing_frame, line.size());
  char dir = 0;
  if (nf == 4) return fail(LogError::trailing_garbage, cols[3]);
  if (nf == 3) {
    if (fields[2] != "R" && fields[2] != "T" && fields[2] != "r" && fields[2] != "t")
      return fail(LogError::bad_direction, cols[2]);
    dir = fields[2][0] == 'r' || fields[2][0] == 'R' ? 'R' : 'T';
  }
  CanFrame f{};
  const LogParse p = parse_frame_at(fields[1], cols[1], f);
  if (!p.ok()) return p;
  out.seconds = sec;
  out.micros = usec;
  out.interface.assign(fields[0].data(), fields[0].size());
  out.frame = f;
  out.direction = dir;
  return {};
}

namespace {

// Appends to o without allocating once o has capacity (the writer reuses one buffer, so logging
// on the node's per-frame path allocates nothing after the first line).
void append_frame(std::string& o, const CanFrame& f) {
  if (f.error) {
    put_hex(o, (f.id & eff_mask) | err_flag, 8);
  } else if (f.extended) {
    put_hex(o, f.id & eff_mask, 8);
  } else {
    put_hex(o, f.id & sff_mask, 3);
  }
  o.push_back('#');
  if (f.rtr && !f.fd && !f.error) {
    o.push_back('R');
    if (f.len != 0 && f.len <= can_max_len) o.push_back(hex_digit(f.len));
    return;
  }
  const uint8_t maxlen = f.fd ? canfd_max_len : can_max_len;
  if (f.fd) {
    o.push_back('#');
    o.push_back(hex_digit(f.fd_flags));
  }
  const uint8_t n = f.len > maxlen ? maxlen : f.len;
  for (uint8_t k = 0; k < n; ++k) put_hex(o, f.data[k], 2);
}

bool append_log_line(std::string& o, uint64_t seconds, uint32_t micros, std::string_view iface,
                     const CanFrame& f, char direction) {
  o.push_back('(');
  char digits[20];
  int nd = 0;
  uint64_t s = seconds;
  do {
    digits[nd++] = char('0' + s % 10u);
    s /= 10u;
  } while (s != 0);
  for (int k = nd; k < 10; ++k) o.push_back('0');
  while (nd > 0) o.push_back(digits[--nd]);
  o.push_back('.');
  const uint32_t us = micros % 1000000u;
  for (uint32_t d = 100000u; d != 0; d /= 10u) o.push_back(char('0' + (us / d) % 10u));
  o.push_back(')');
  o.push_back(' ');
  o.append(iface.data(), iface.size());
  o.push_back(' ');
  append_frame(o, f);
  if (direction == 'R' || direction == 'T') {
    o.push_back(' ');
    o.push_back(direction);
  }
  const bool iface_ok = !iface.empty() && iface.size() < 16 &&
                        iface.find_first_of(" \t\n\r") == std::string_view::npos;
  return is_well_formed(f) && micros < 1000000u && iface_ok;
}

}  // namespace

std::string format_frame(const CanFrame& f) {
  std::string o;
  append_frame(o, f);
  return o;
}

bool format_log_line(const LogRecord& r, std::string& out) {
  out.clear();
  return append_log_line(out, r.seconds, r.micros, r.interface, r.frame, r.direction);
}

std::string format_log_line(uint64_t seconds, uint32_t micros, std::string_view interface,
                            const CanFrame& f) {
  std::string o;
  append_log_line(o, seconds, micros, interface, f, 0);
  return o;
}

bool LogReader::next(LogRecord& rec) {
  while (std::getline(in_, line_)) {
    ++line_no_;
    std::string_view v = line_;
    if (!v.empty() && v.back() == '\r') v.remove_suffix(1);
    if (v.empty() || v[0] == '#') continue;
    err_ = parse_log_line(v, rec);
    return err_.ok();
  }
  err_ = {};
  return false;
}

std::string LogReader::describe_error() const {
  std::string d = "line " + std::to_string(line_no_) + ", column " +
                  std::to_string(err_.column + 1) + ": " + to_string(err_.error);
  // Name the byte itself, escaped: printed as is, a NUL or control byte would cut or garble
  // the message.
  if (err_.error == LogError::non_ascii && err_.column < line_.size())
    d += " " + escape_byte(static_cast<unsigned char>(line_[err_.column]));
  return d;
}

bool LogWriter::write(const LogRecord& r) {
  return write(r.seconds, r.micros, r.interface, r.frame, r.direction);
}

bool LogWriter::write(uint64_t seconds, uint32_t micros, std::string_view interface,
                      const CanFrame& f, char direction) {
  buf_.clear();
  const bool ok = append_log_line(buf_, seconds, micros, interface, f, direction);
  buf_.push_back('\n');
  out_.write(buf_.data(), std::streamsize(buf_.size()));
  return ok && bool(out_);
}

}  // namespace qsmf::hal
