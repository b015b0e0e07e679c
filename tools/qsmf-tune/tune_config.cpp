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

std::string with_channel_keys(std::string_view text, const std::string& channel,
                              const std::vector<KeyValue>& set,
                              const std::vector<std::string>& drop, const std::string& filename) {
  std::string out;
  out.reserve(text.size() + 64);
  bool in_section = false, found_section = false, inserted = false;
  std::vector<bool> found(set.size(), false);
  // The keys of `set` past F and alpha that the section lacks go after its alpha line.
  auto insert_missing = [&](const std::string& eol) {
    for (size_t i = 2; i < set.size(); ++i)
      if (!found[i]) out += set[i].key + " = " + set[i].value + eol;
    inserted = true;
  };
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
    bool dropped = false, after_alpha = false;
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
        for (size_t i = 0; i < set.size(); ++i)
          if (key == set[i].key) {
            found[i] = true;
            replaced =
                std::string(line.substr(0, vb)) + set[i].value + std::string(line.substr(ve));
            after_alpha = i == 1;
          }
        for (const std::string& d : drop) dropped = dropped || key == d;
      }
    }
    const std::string ending = eol < text.size() ? (line.ends_with('\r') ? "\r\n" : "\n") : "";
    if (!dropped) {
      if (!replaced.empty())
        out += replaced;
      else
        out += line;
      if (eol < text.size()) out += '\n';
    }
    if (after_alpha && !inserted) insert_missing(ending.empty() ? "\n" : ending);
    pos = next;
  }
  if (!found_section)
    throw UsageError(filename + ": no [channel " + channel + "] to write F and alpha into");
  if (!found[0] || !found[1])
    throw UsageError(filename + ": [channel " + channel + "] has no '" +
                     (found[0] ? "alpha" : "F") + "' line to replace");
  return out;
}

std::string with_channel_params(std::string_view text, const std::string& channel,
                                const std::string& F, const std::string& alpha,
                                const std::string& filename) {
  return with_channel_keys(text, channel, {{"F", F}, {"alpha", alpha}}, {}, filename);
}

}  // namespace qsmf::cli
