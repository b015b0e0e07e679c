#pragma once
// A qsmf-node configuration as text, line by line, split as the node's parser splits it ('#'
// starts a comment; spaces, tabs and a CR around a section name, key or value are not part of
// it), for the tools that rewrite a few values and keep every other byte: qsmf-node
// --write-config (learned_config.hpp) and qsmf-tune --write-config.
#include <stddef.h>

#include <algorithm>
#include <optional>
#include <string>
#include <string_view>

namespace qsmf::node {

struct ConfigLine {
  std::string_view body;                  // the line without its '\n' and without a CR before it
  bool crlf = false;                      // the line ends "\r\n" (or "\r" at the end of the text)
  bool last = false;                      // the text's last line has no '\n'
  bool header = false;                    // a section header, "[...]"
  std::string_view section;               // its name ("channel wheel")
  std::string_view channel;               // a [channel NAME] header's NAME, else empty
  std::string_view key;                   // a key line's key, else empty
  size_t value_begin = 0, value_end = 0;  // a key line's value: body[value_begin, value_end)

  // The line's own ending, as the text has it.
  std::string end() const { return std::string(crlf ? "\r" : "") + (last ? "" : "\n"); }
  // A new line's ending in this file's style.
  const char* newline() const { return crlf ? "\r\n" : "\n"; }
  // The line with its value replaced by v (its comment, spacing and ending kept).
  std::string with_value(std::string_view v) const {
    return std::string(body.substr(0, value_begin)) + std::string(v) +
           std::string(body.substr(value_end)) + end();
  }
};

// Calls edit(line) for every line of text in order and returns the text with each line replaced
// by what edit returns (std::nullopt: the line as it was; a string: written instead of the line
// and its ending, so "" drops the line).
template <class Edit> std::string rewrite_config(std::string_view text, Edit&& edit) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  auto trim = [&](std::string_view s) {
    size_t b = 0, e = s.size();
    while (b < e && blank(s[b])) ++b;
    while (e > b && blank(s[e - 1])) --e;
    return std::pair<size_t, size_t>{b, e};
  };
  std::string out;
  out.reserve(text.size() + 64);
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    const size_t next = eol == std::string_view::npos ? text.size() : eol + 1;
    if (eol == std::string_view::npos) eol = text.size();
    ConfigLine l;
    l.body = text.substr(pos, eol - pos);
    l.last = eol == text.size();
    l.crlf = l.body.ends_with('\r');
    if (l.crlf) l.body.remove_suffix(1);
    const std::string_view live = l.body.substr(0, std::min(l.body.find('#'), l.body.size()));
    const auto [b, e] = trim(live);
    if (b < e && live[b] == '[') {
      l.header = true;
      const std::string_view inside = live.substr(b + 1, e > b + 1 ? e - b - 2 : 0);
      const auto [nb, ne] = trim(inside);
      l.section = inside.substr(nb, ne - nb);
      if (l.section.substr(0, 8) == "channel ") {
        const std::string_view n = l.section.substr(8);
        const auto [cb, ce] = trim(n);
        l.channel = n.substr(cb, ce - cb);
      }
    } else if (b < e) {
      const size_t eq = live.find('=', b);
      if (eq != std::string_view::npos) {
        const auto [kb, ke] = trim(live.substr(0, eq));
        const auto [vb, ve] = trim(live.substr(eq + 1, e - eq - 1));
        l.key = live.substr(kb, ke - kb);
        l.value_begin = eq + 1 + vb;
        l.value_end = eq + 1 + ve;
      }
    }
    const std::optional<std::string> r = edit(l);
    if (r)
      out += *r;
    else
      out += text.substr(pos, next - pos);
    pos = next;
  }
  return out;
}

}  // namespace qsmf::node
