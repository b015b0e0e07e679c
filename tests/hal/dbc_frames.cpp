// dbc_frames: prints frames made by qsmf's encoders and channels, one per line, with the physical
// values the C++ side means by them:
//   <candump frame>\t<message name>\t<signal>=<value>,<signal>=<value>,...
// dbc_check.py decodes each frame with python3-canmatrix and hal/qsmf.dbc and compares.
#include <cmath>
#include <cstdio>
#include <string>

#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/host/candump_log.hpp"

using namespace qsmf::hal;

namespace {

void emit(const CanFrame& f, const char* msg, const std::string& sig) {
  std::printf("%s\t%s\t%s\n", format_frame(f).c_str(), msg, sig.c_str());
}

std::string kv(const char* name, double v) {
  char b[96];
  std::snprintf(b, sizeof b, "%s=%.17g,", name, v);
  return b;
}

std::string status_kv(uint8_t s) {
  return kv("Rejected", s & 1) + kv("Stale", (s >> 1) & 1) + kv("Saturated", (s >> 2) & 1) +
         kv("Lost", (s >> 3) & 1);
}

template <class Ch> void run_channel(Ch& ch, const char* msg, const char* vname, const char* dname,
                                     double to_wire_unit, const CanFrame* in, int n) {
  for (int i = 0; i < n; ++i) {
    CanFrame out;
    const ChannelEvent ev = ch.on_frame(in[i], out);
    if (!ev.published) continue;
    OutputMsg m;
    parse(out, ch.output_id(), m);
    // The physical values the filter computed, in the DBC's units (not the wire integers).
    emit(out, msg,
         kv(vname, ch.value() * to_wire_unit) + kv(dname, ch.derivative() * to_wire_unit) +
             status_kv(m.status) + kv("Alive", m.alive));
  }
}

}  // namespace

int main() {
  // Sensor frames, raw fields.
  const EncoderMsg enc[] = {{0, 0, 0}, {0xFFFFFFFFu, 65535, 255}, {0x12345678u, 1000, 7}};
  for (const auto& m : enc)
    emit(encode(default_encoder_id, m), "EncoderRaw",
         kv("Count", m.count) + kv("Timestamp", m.timestamp_us) + kv("Alive", m.alive));
  const UltrasonicMsg us[] = {{3261, 10, 0}, {no_echo, 20000, 1}, {0, 65535, 255}};
  for (const auto& m : us)
    emit(encode(default_ultrasonic_id, m), "UltrasonicRaw",
         kv("EchoTime", m.echo_us) + kv("Timestamp", m.timestamp_us) + kv("Alive", m.alive));

  // Encoder angle channel (float, degrees), a sinusoid through the count wrap with impulses.
  CanFrame in[400];
  for (int k = 0; k < 400; ++k) {
    const double deg = 30.0 * std::sin(0.02 * k) + (k % 50 == 25 ? 20.0 : 0.0);
    const uint32_t count = uint32_t(int64_t(std::llround(deg / 360.0 * 4096)) - 5);
    in[k] = encode(default_encoder_id, EncoderMsg{count, uint16_t(k * 1000), uint8_t(k)});
  }
  {
    Channel<EncoderCodec<float>>::Config c;
    c.codec.counts_per_rev = 4096;
    c.codec.mode = EncoderMode::angle;
    c.params = {20000.0, 4.0, 0.001};
    Channel<EncoderCodec<float>> ch{c};
    run_channel(ch, "EncoderAngleOut", "Angle", "Velocity", 1.0, in, 400);
  }
  {  // velocity mode in radians: the wire is degrees
    Channel<EncoderCodec<double>>::Config c;
    c.codec.counts_per_rev = 4096;
    c.codec.mode = EncoderMode::velocity;
    c.codec.unit = AngleUnit::radians;
    c.params = {2000.0, 4.0, 0.001};
    Channel<EncoderCodec<double>> ch{c};
    run_channel(ch, "EncoderVelocityOut", "Velocity", "Acceleration", 180.0 / pi, in, 400);
  }
  {  // ultrasonic in fixed point, no echo as the maximum range
    CanFrame uin[300];
    for (int k = 0; k < 300; ++k) {
      const uint16_t t = uint16_t(3000 + 500 * std::sin(0.03 * k));
      uin[k] =
          encode(default_ultrasonic_id, UltrasonicMsg{k % 23 == 4 ? no_echo : t, 0, uint8_t(k)});
    }
    Channel<UltrasonicCodec<qsmf::q16_16>>::Config c;
    c.params = {500.0, 4.0, 0.01};
    Channel<UltrasonicCodec<qsmf::q16_16>> ch{c};
    run_channel(ch, "UltrasonicOut", "Distance", "Velocity", 1.0, uin, 300);
    CanFrame st;
    ch.stale(st);
    OutputMsg m;
    parse(st, ch.output_id(), m);
    emit(st, "UltrasonicOut", kv("Distance", ch.value()) + status_kv(m.status));
  }
  // Node status, every counter.
  static const char* names[] = {
      "FramesIn",    "FramesOut",        "RejectedId",     "RejectedFormat", "RejectedLength",
      "RejectedCrc", "RejectedRepeated", "RejectedRange",  "Lost",           "BusErrors",
      "RxOverflow",  "TxDropped",        "FilterRejected", "Saturated",      "Stale",
      "UptimeS"};
  for (uint8_t c = 0; c < status_counter_count; ++c) {
    const uint32_t v = c == 3 ? 0xFFFFFFFFu : 1000u * c + 7u;
    const uint8_t chan = c % 3 == 0 ? status_channel_node : c;
    emit(encode(default_node_status_id, StatusMsg{StatusCounter(c), chan, v, uint8_t(c + 200)}),
         "NodeStatus",
         kv("Counter", c) + kv("Channel", chan) + kv(names[c], v) + kv("Alive", c + 200));
  }
  return 0;
}
