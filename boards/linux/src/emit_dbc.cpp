// The DBC of a node's outputs: see emit_dbc.hpp.
#include "emit_dbc.hpp"

#include <algorithm>

#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/protocol_dbc.hpp"

namespace qsmf::node {

namespace {

constexpr const char* node_name = "QsmfNode";
constexpr const char* consumer = "Consumer";

// A channel name as a DBC identifier: [A-Za-z0-9_], not starting with a digit.
std::string dbc_identifier(const std::string& s) {
  std::string out;
  for (char ch : s)
    out +=
        (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ? ch : '_';
  if (out.empty() || (out[0] >= '0' && out[0] <= '9')) out = "Ch_" + out;
  return out;
}

// The names and units of a qsmf output frame, by what the channel publishes.
hal::OutputMessageNames names_for(hal::OutputKind k, const std::string& channel,
                                  const std::string& unit) {
  const std::string suffix = "_" + dbc_identifier(channel);
  switch (k) {
    case hal::OutputKind::encoder_angle:
      return {"EncoderAngleOut" + suffix, "Angle", "Velocity", "deg", "deg/s"};
    case hal::OutputKind::encoder_velocity:
      return {"EncoderVelocityOut" + suffix, "Velocity", "Acceleration", "deg/s", "deg/s^2"};
    case hal::OutputKind::ultrasonic:
      return {"UltrasonicOut" + suffix, "Distance", "Velocity", "cm", "cm/s"};
    case hal::OutputKind::scaled:
    case hal::OutputKind::dbc_message: break;
  }
  return {dbc_identifier(channel) + "Out", "Value", "Derivative", unit,
          unit.empty() ? "1/s" : unit + "/s"};
}

}  // namespace

bool node_dbc(const Node& node, std::string& text, std::string& error) {
  hal::Dbc out;
  out.file = "qsmf-node --emit-dbc";
  out.nodes = {node_name, consumer};
  std::vector<std::string> comments;
  const NodeConfig& cfg = node.config();
  for (size_t i = 0; i < node.channel_count(); ++i) {
    const ChannelConfig& c = cfg.channels[i];
    const hal::ChannelInterface& ch = node.channel(i);
    const hal::OutputKind kind = ch.output_kind();
    hal::DbcMessage m;
    std::string comment = "qsmf-node channel '" + c.name + "'";
    if (kind == hal::OutputKind::dbc_message) {
      hal::Dbc file;
      std::string why;
      if (!hal::load_dbc(c.dbc.file, file, why)) {
        error = "channel '" + c.name + "': " + why;
        return false;
      }
      const hal::DbcMessage* found = file.find(c.dbc.output_message);
      if (found == nullptr) {
        error =
            "channel '" + c.name + "': no message '" + c.dbc.output_message + "' in " + c.dbc.file;
        return false;
      }
      m = *found;
      m.transmitter = node_name;
      comment += ": " + c.dbc.signal + " filtered, as " + c.dbc.file + " describes the message";
    } else {
      std::string unit;
      hal::OutputScale scale = hal::output_scale(kind);
      if (kind == hal::OutputKind::scaled) {
        scale = {c.dbc.channel.value_lsb, c.dbc.channel.derivative_lsb};
        hal::Dbc file;
        std::string why;
        if (hal::load_dbc(c.dbc.file, file, why))
          if (const hal::DbcMessage* in = file.find(c.dbc.channel.in.id))
            if (const hal::DbcSignalDef* s =
                    in->find(c.dbc.signal.substr(c.dbc.signal.find('.') + 1)))
              unit = s->unit;
        comment += ": " + c.dbc.signal + " filtered";
      }
      m = hal::output_message(names_for(kind, c.name, unit), ch.output_id(), scale.value_lsb,
                              scale.derivative_lsb, node_name, consumer);
      comment += " (qsmf output frame, hal/PROTOCOL.md)";
    }
    for (const hal::DbcMessage& o : out.messages)
      if (o.name == m.name || o.id == m.id) {
        error = "channel '" + c.name + "': its output message " + m.name +
                " has the name or identifier of " + o.name;
        return false;
      }
    for (const hal::DbcSignalDef& sig : m.signals)  // BU_ lists every receiver the file names
      for (const std::string& r : sig.receivers)
        if (std::find(out.nodes.begin(), out.nodes.end(), r) == out.nodes.end())
          out.nodes.push_back(r);
    out.messages.push_back(m);
    comments.push_back(comment);
  }
  if (cfg.status_period_ms > 0) {
    out.messages.push_back(hal::status_message(cfg.status_id, node_name, consumer));
    comments.push_back("qsmf-node status: 16 counters, multiplexed, every " +
                       std::to_string(cfg.status_period_ms) + " ms");
  }
  text = hal::format_dbc(out, comments);
  return true;
}

}  // namespace qsmf::node
