// qsmf's frames as DBC messages: see protocol_dbc.hpp.
#include "qsmf/hal/host/protocol_dbc.hpp"

#include "qsmf/hal/can_frame.hpp"

namespace qsmf::hal {

namespace {

DbcSignalDef field(const std::string& name, unsigned start, unsigned length, bool is_signed,
                   double factor, double min, double max, const std::string& unit,
                   const std::string& receiver) {
  DbcSignalDef d;
  d.name = name;
  d.unit = unit;
  if (!receiver.empty()) d.receivers.push_back(receiver);
  d.signal.start_bit = uint16_t(start);
  d.signal.length = uint8_t(length);
  d.signal.order = ByteOrder::intel;  // every qsmf field is little-endian (PROTOCOL.md)
  d.signal.is_signed = is_signed;
  d.signal.factor = factor;
  d.signal.min = min;
  d.signal.max = max;
  return d;
}

// frames_in -> FramesIn, uptime_s -> UptimeS: the names hal/qsmf.dbc gives the counters.
std::string camel(const char* snake) {
  std::string s;
  bool up = true;
  for (const char* p = snake; *p != '\0'; ++p) {
    if (*p == '_') {
      up = true;
      continue;
    }
    s += up && *p >= 'a' && *p <= 'z' ? char(*p - 'a' + 'A') : *p;
    up = false;
  }
  return s;
}

}  // namespace

DbcMessage output_message(const OutputMessageNames& n, FrameId id, double value_lsb,
                          double derivative_lsb, const std::string& transmitter,
                          const std::string& receiver) {
  DbcMessage m;
  m.name = n.message;
  m.id = id;
  m.len = output_layout::len;
  m.transmitter = transmitter;
  m.signals.push_back(field(n.value, 8 * output_layout::value, 24, true, value_lsb,
                            i24_min * value_lsb, i24_max * value_lsb, n.value_unit, receiver));
  m.signals.push_back(field(n.derivative, 8 * output_layout::derivative, 24, true, derivative_lsb,
                            i24_min * derivative_lsb, i24_max * derivative_lsb, n.derivative_unit,
                            receiver));
  const unsigned status = 8 * output_layout::status_alive;
  m.signals.push_back(field("Rejected", status + 0, 1, false, 1, 0, 1, "", receiver));
  m.signals.push_back(field("Stale", status + 1, 1, false, 1, 0, 1, "", receiver));
  m.signals.push_back(field("Saturated", status + 2, 1, false, 1, 0, 1, "", receiver));
  m.signals.push_back(field("Lost", status + 3, 1, false, 1, 0, 1, "", receiver));
  m.signals.push_back(field("Alive", status + 4, 4, false, 1, 0, 15, "", receiver));
  m.signals.push_back(field("Crc", 8 * output_layout::crc, 8, false, 1, 0, 255, "", receiver));
  return m;
}

DbcMessage status_message(FrameId id, const std::string& transmitter, const std::string& receiver) {
  DbcMessage m;
  m.name = "NodeStatus";
  m.id = id;
  m.len = status_layout::len;
  m.transmitter = transmitter;
  DbcSignalDef counter = field("Counter", 8 * status_layout::counter, 8, false, 1, 0,
                               status_counter_count - 1, "", receiver);
  counter.signal.mux = MuxRole::multiplexor;
  m.signals.push_back(counter);
  m.multiplexor = 0;
  m.signals.push_back(
      field("Channel", 8 * status_layout::channel, 8, false, 1, 0, 255, "", receiver));
  for (uint8_t k = 0; k < status_counter_count; ++k) {
    const StatusCounter c = StatusCounter(k);
    const char* unit = c == StatusCounter::filter_rejected ? "samples"
                       : c == StatusCounter::uptime_s      ? "s"
                                                           : "frames";
    DbcSignalDef v = field(camel(to_string(c)), 8 * status_layout::value, 32, false, 1, 0,
                           4294967295.0, unit, receiver);
    v.signal.mux = MuxRole::multiplexed;
    v.signal.mux_value = k;
    m.signals.push_back(v);
  }
  m.signals.push_back(field("Alive", 8 * status_layout::alive, 8, false, 1, 0, 255, "", receiver));
  m.signals.push_back(field("Crc", 8 * status_layout::crc, 8, false, 1, 0, 255, "", receiver));
  return m;
}

}  // namespace qsmf::hal
