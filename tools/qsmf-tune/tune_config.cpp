#include "tune_config.hpp"

#include "options.hpp"  // UsageError

namespace qsmf::cli {
namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// [b, e) of s without the blanks at either end.
void trim_span(std::string_view s, size_t& b, size_t& e) {
  while (b < e && blank(s[b])) ++b;
  while (e > b && blank(s[e - 1])) --e;
}

}  // namespace

std::string with_channel_params(std::string_view text, const std::string& channel,
                                const std::string& F, const std::string& alpha,
                                const std::string& filename) {
  std::string out;
  out.reserve(text.size() + 32);
  bool in_section = false, found_section = false, found_F = false, found_alpha = false;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    const size_t next = eol == std::string_view::npos ? text.size() : eol + 1;
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);  // without the '\n'
    size_t b = 0, e = line.find('#');
    if (e == std::string_view::npos) e = line.size();
    trim_span(line, b, e);
    std::string replaced;
    if (b < e && line[b] == '[') {
      std::string_view name = line.substr(b + 1, e - b - 2);
      size_t nb = 0, ne = name.size();
      trim_span(name, nb, ne);
      name = name.substr(nb, ne - nb);
      in_section = false;
      if (name.substr(0, 8) == "channel ") {
        std::string_view n = name.substr(8);
        size_t cb = 0, ce = n.size();
        trim_span(n, cb, ce);
        in_section = n.substr(cb, ce - cb) == channel;
        found_section = found_section || in_section;
      }
    } else if (in_section && b < e) {
      const size_t eq = line.find('=', b);
      if (eq != std::string_view::npos && eq < e) {
        size_t kb = b, ke = eq, vb = eq + 1, ve = e;
        trim_span(line, kb, ke);
        trim_span(line, vb, ve);
        const std::string_view key = line.substr(kb, ke - kb);
        const std::string* value = key == "F" ? &F : key == "alpha" ? &alpha : nullptr;
        if (value) {
          (key == "F" ? found_F : found_alpha) = true;
          replaced = std::string(line.substr(0, vb)) + *value + std::string(line.substr(ve));
        }
      }
    }
    if (!replaced.empty())
      out += replaced;
    else
      out += line;
    if (eol < text.size()) out += '\n';
    pos = next;
  }
  if (!found_section)
    throw UsageError(filename + ": no [channel " + channel + "] to write F and alpha into");
  if (!found_F || !found_alpha)
    throw UsageError(filename + ": [channel " + channel + "] has no '" + (found_F ? "alpha" : "F") +
                     "' line to replace");
  return out;
}

}  // namespace qsmf::cli
