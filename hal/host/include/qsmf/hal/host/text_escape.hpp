#pragma once
// Host only: showing untrusted text in an error message. A NUL ends a C string, so a message that
// quotes it is cut there (no closing quote, no reason); other control bytes move the cursor or
// garble the terminal; a broken UTF-8 sequence makes the message undecodable for the tool that
// reads it. Every reader of text files (qsmf-filter, qsmf-sim, the node's config, candump logs)
// refuses such bytes with find_control_byte() and quotes the offending text through escape_text().
#include <cstddef>
#include <string>
#include <string_view>

namespace qsmf::hal {

// The bytes no text value may hold: 0x00-0x1F except tab, and 0x7F (DEL). Bytes from 0x80 on
// are left to the reader (UTF-8 text is allowed where a reader allows letters).
constexpr bool is_control_byte(unsigned char c) { return (c < 0x20 && c != '\t') || c == 0x7F; }

// The 0-based position of the first control byte in s, or std::string_view::npos. A reader
// calls it on a line without its line end ("\n", or "\r\n" of a CRLF file).
std::size_t find_control_byte(std::string_view s);

// s as a message may show it: printable ASCII and well-formed UTF-8 (U+00A0 and up) as they are,
// a backslash as "\\", and every other byte (control bytes, tab and DEL, C1 controls, bytes of
// a malformed or overlong UTF-8 sequence) as "\xhh", e.g. "2\x003". Reading the result back
// with these rules gives s again.
std::string escape_text(std::string_view s);

// "\xhh" of one byte, for messages that name the offending byte itself.
std::string escape_byte(unsigned char c);

}  // namespace qsmf::hal
