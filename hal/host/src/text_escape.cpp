// Escaping untrusted text for messages: see text_escape.hpp.
#include "qsmf/hal/host/text_escape.hpp"

namespace qsmf::hal {

namespace {

// The length of the well-formed UTF-8 sequence of a printable character (U+00A0 and up, no
// surrogate, no overlong form, at most U+10FFFF) starting at s[i], or 0 if there is none there.
std::size_t utf8_printable_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  std::size_t n = 0;
  char32_t cp = 0;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
    cp = b0 & 0x1Fu;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    cp = b0 & 0x0Fu;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    cp = b0 & 0x07u;
  } else {
    return 0;  // ASCII, a stray continuation byte, or a lead byte that no valid sequence has
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3Fu);
  }
  const char32_t min_of_length[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < min_of_length[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  if (cp < 0xA0) return 0;  // C1 controls U+0080-U+009F
  return n;
}

}  // namespace

std::size_t find_control_byte(std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i)
    if (is_control_byte(static_cast<unsigned char>(s[i]))) return i;
  return std::string_view::npos;
}

std::string escape_byte(unsigned char c) {
  static constexpr char hex[] = "0123456789abcdef";
  return {'\\', 'x', hex[c >> 4], hex[c & 0xFu]};
}

std::string escape_text(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\\') {
      out += "\\\\";
      ++i;
    } else if (c >= 0x20 && c < 0x7F) {
      out.push_back(static_cast<char>(c));
      ++i;
    } else if (const std::size_t n = c >= 0x80 ? utf8_printable_length(s, i) : 0; n != 0) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      out += escape_byte(c);
      ++i;
    }
  }
  return out;
}

}  // namespace qsmf::hal
