#pragma once
// qsmf-node --write-config: the config file with what each F = auto channel has learned written
// in, so that the tuning it found can be kept (and deployed where no AutoFilter runs).
#include <string>
#include <string_view>

#include "node.hpp"

namespace qsmf::node {

// `text` (the config file) with, in each [channel NAME] whose channel in `node` is F = auto, the
// value of its F line replaced by the live F and of its alpha line by the live alpha (%.17g),
// and its F_min and F_max lines commented out ("# F_min = ...  # F = auto's range"), which a fixed F
// does not take: a fixed-tuning config that loads as it is. Every other byte stays as it was.
// Lines are split as the parser splits them ('#' starts a comment, blanks around key and value
// are not part of them).
std::string with_learned_tuning(std::string_view text, const Node& node);

}  // namespace qsmf::node
