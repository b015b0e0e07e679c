#pragma once
// qsmf-node --emit-dbc OUT.dbc: the DBC of everything a node publishes, so that any DBC tool
// (canmatrix, cantools, SavvyCAN) decodes its outputs: each channel's output message (qsmf's
// output frame at the channel's identifier and scales, or the DBC message a sensor = dbc channel
// writes, copied from its file) and the node-status frame when status frames are on.
#include <string>

#include "node.hpp"

namespace qsmf::node {

// The DBC text. false with error (a DBC file that can no longer be read, or message names that
// clash) naming the channel.
bool node_dbc(const Node& node, std::string& text, std::string& error);

}  // namespace qsmf::node
