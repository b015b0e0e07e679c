// Writes docs/node-keys.md: every key of qsmf-node's config, from the table its parser reads
// (config.cpp), with the defaults read from the HAL's own configs. ctest
// boards.linux.node_keys_documented checks the committed file is what this writes.
#include <cstdio>

#include "config.hpp"

int main() {
  std::fputs(
      "# qsmf-node's configuration keys\n\n"
      "Every key of a qsmf-node config file (`boards/linux/qsmf-node.example.conf` shows them in\n"
      "use; the node itself: [node.md](node.md)), from the one table the node's parser reads\n"
      "(`boards/linux/src/config.cpp`); each default is read from the config the key sets, for a\n"
      "sensor's own keys the HAL's (`hal::EncoderCodecConfig`, `hal::UltrasonicDecoder::Config`,\n"
      "`hal::DbcChannelConfig`, ...). A key for one sensor in another sensor's channel is "
      "refused,\n"
      "naming both. Written by `build/default/bin/qsmf-node-keys > docs/node-keys.md`.\n\n",
      stdout);
  std::fputs(qsmf::node::key_reference().c_str(), stdout);
  return 0;
}
