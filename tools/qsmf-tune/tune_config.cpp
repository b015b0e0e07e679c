#include "tune_config.hpp"

#include "config_text.hpp"
#include "options.hpp"  // UsageError

namespace qsmf::cli {

std::string with_channel_keys(std::string_view text, const std::string& channel,
                              const std::vector<KeyValue>& set,
                              const std::vector<std::string>& drop, const std::string& filename) {
  // First which keys of `set` the section has, wherever they stand: one after its alpha line
  // (velocity, written by an earlier --write-config) is replaced there, not added again.
  std::vector<bool> present(set.size(), false);
  bool in_section = false;
  node::rewrite_config(text, [&](const node::ConfigLine& l) -> std::optional<std::string> {
    if (l.header) in_section = !l.channel.empty() && l.channel == channel;
    if (in_section && !l.header && !l.key.empty())
      for (size_t i = 0; i < set.size(); ++i) present[i] = present[i] || l.key == set[i].key;
    return std::nullopt;
  });
  bool found_section = false, inserted = false;
  in_section = false;
  const std::string out =
      node::rewrite_config(text, [&](const node::ConfigLine& l) -> std::optional<std::string> {
        if (l.header) {
          in_section = !l.channel.empty() && l.channel == channel;
          found_section = found_section || in_section;
          return std::nullopt;
        }
        if (!in_section || l.key.empty()) return std::nullopt;
        for (const std::string& d : drop)
          if (l.key == d) return std::string();
        for (size_t i = 0; i < set.size(); ++i) {
          if (l.key != set[i].key) continue;
          std::string r = l.with_value(set[i].value);
          // The keys of `set` past F and alpha that the section lacks go after its alpha line.
          if (i == 1 && !inserted) {
            if (l.last) r += l.newline();
            for (size_t j = 2; j < set.size(); ++j)
              if (!present[j]) r += set[j].key + " = " + set[j].value + l.newline();
            inserted = true;
          }
          return r;
        }
        return std::nullopt;
      });
  if (!found_section)
    throw UsageError(filename + ": no [channel " + channel + "] to write F and alpha into");
  if (!present[0] || !present[1])
    throw UsageError(filename + ": [channel " + channel + "] has no '" +
                     (present[0] ? "alpha" : "F") + "' line to replace");
  return out;
}

std::string with_channel_params(std::string_view text, const std::string& channel,
                                const std::string& F, const std::string& alpha,
                                const std::string& filename) {
  return with_channel_keys(text, channel, {{"F", F}, {"alpha", alpha}}, {}, filename);
}

}  // namespace qsmf::cli
