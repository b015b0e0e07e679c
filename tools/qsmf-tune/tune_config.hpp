#pragma once
// --write-config: a qsmf-node configuration with one channel's F and alpha replaced and every
// other byte as it was (comments, spacing, line endings, the other sections).
#include <string>
#include <string_view>
#include <vector>

#include "qsmf/tune/format.hpp"

namespace qsmf::cli {

// Returns `text` with the values of the keys F and alpha in [channel NAME] replaced by F and
// alpha (as written). Lines are split as qsmf-node's parser splits them ('#' starts a comment,
// spaces and tabs around key and value are not part of them). Throws UsageError if the section
// or one of the keys is missing.
std::string with_channel_params(std::string_view text, const std::string& channel,
                                const std::string& F, const std::string& alpha,
                                const std::string& filename);

using KeyValue = qsmf::tune::NodeKey;  // qsmf::tune::node_keys gives them
// The same for the keys of `set`, whose first two are F and alpha (required, as above); a later
// key the section lacks is added after its alpha line (one it has, before or after alpha, is
// replaced where it stands), and the lines of the keys in `drop` are left out (qsmf-tune's
// velocity choice: velocity, velocity_ratio and velocity_gate).
std::string with_channel_keys(std::string_view text, const std::string& channel,
                              const std::vector<KeyValue>& set,
                              const std::vector<std::string>& drop, const std::string& filename);

}  // namespace qsmf::cli
