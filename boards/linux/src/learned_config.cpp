#include "learned_config.hpp"

#include <stdio.h>

namespace qsmf::node {
namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// [b, e) of s without the blanks at either end.
void trim_span(std::string_view s, size_t& b, size_t& e) {
  while (b < e && blank(s[b])) ++b;
  while (e > b && blank(s[e - 1])) --e;
}

std::string text_of(double x) {
  char b[40];
  snprintf(b, sizeof b, "%.17g", x);
  return b;
}

// The live tuning of the channel named `name` if it is F = auto in the node.
ChannelTuning tuning_of(const Node& node, std::string_view name) {
  for (size_t i = 0; i < node.channel_count(); ++i)
    if (node.channel_name(i) == name) return node.tuning(i);
  return ChannelTuning{};
}

}  // namespace

std::string with_learned_tuning(std::string_view text, const Node& node) {
  std::string out;
  out.reserve(text.size() + 64);
  ChannelTuning in{};  // the section's channel; is_auto false outside an F = auto channel
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    const size_t next = eol == std::string_view::npos ? text.size() : eol + 1;
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    size_t b = 0, e = line.find('#');
    if (e == std::string_view::npos) e = line.size();
    trim_span(line, b, e);
    std::string replaced;
    if (b < e && line[b] == '[') {
      std::string_view name = line.substr(b + 1, e > b + 1 ? e - b - 2 : 0);
      size_t nb = 0, ne = name.size();
      trim_span(name, nb, ne);
      name = name.substr(nb, ne - nb);
      in = ChannelTuning{};
      if (name.substr(0, 8) == "channel ") {
        std::string_view n = name.substr(8);
        size_t cb = 0, ce = n.size();
        trim_span(n, cb, ce);
        in = tuning_of(node, n.substr(cb, ce - cb));
      }
    } else if (in.is_auto && b < e) {
      const size_t eq = line.find('=', b);
      if (eq != std::string_view::npos && eq < e) {
        size_t kb = b, ke = eq, vb = eq + 1, ve = e;
        trim_span(line, kb, ke);
        trim_span(line, vb, ve);
        const std::string_view key = line.substr(kb, ke - kb);
        if (key == "F" || key == "alpha")
          replaced = std::string(line.substr(0, vb)) + text_of(key == "F" ? in.F : in.alpha) +
                     std::string(line.substr(ve));
        else if (key == "F_min" || key == "F_max")
          replaced = "# " + std::string(line) + "  # F = auto's range (qsmf-node --write-config)";
      }
    }
    out += replaced.empty() ? std::string(line) : replaced;
    if (eol < text.size()) out += '\n';
    pos = next;
  }
  return out;
}

}  // namespace qsmf::node
