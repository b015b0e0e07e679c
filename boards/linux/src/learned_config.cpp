#include "learned_config.hpp"

#include <stdio.h>

#include "config_text.hpp"

namespace qsmf::node {
namespace {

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
  ChannelTuning in{};  // the section's channel; is_auto false outside an F = auto channel
  return rewrite_config(text, [&](const ConfigLine& l) -> std::optional<std::string> {
    if (l.header) {
      in = l.channel.empty() ? ChannelTuning{} : tuning_of(node, l.channel);
      return std::nullopt;
    }
    if (!in.is_auto) return std::nullopt;
    if (l.key == "F" || l.key == "alpha")
      return l.with_value(text_of(l.key == "F" ? in.F : in.alpha));
    if (l.key == "F_min" || l.key == "F_max" || l.key == "objective" || l.key == "search")
      return "# " + std::string(l.body) + "  # F = auto's range (qsmf-node --write-config)" +
             l.end();
    return std::nullopt;
  });
}

}  // namespace qsmf::node
