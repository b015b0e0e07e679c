// Driver for test_dbc_canmatrix.py: reads a DBC with qsmf's parser and prints, for the script to
// compare with python3-canmatrix,
//   --format:    the DBC as format_dbc() writes it back (the writer's round trip through
//     canmatrix and through this parser);
//   --describe:  one "M" line per message and one "S" line per signal, tab-separated:
//     M name dbc_id len fd unsupported(0/1) signal_count
//     S message signal start_bit length order(1 Intel, 0 Motorola) signed type(0 int, 1 float,
//       2 double) mux(-, M, or the mN value) factor offset min max unit
//   (default): for every frame on standard input (the cansend form, "123#11223344" or
//     "123##0..."; one per line), the signals the frame carries (the multiplexor selects), one
//     line each:
//     V frame_index signal raw_bits(hex) physical(%.17g) in_range(0/1) packed(hex) reencoded(hex)
//   where packed is the raw value inserted alone into a zeroed payload of the message's length,
//   and reencoded is from_physical(physical) (the raw value the encoder picks back, "-" for a
//   value the encoder need not reproduce: NaN, or an integer beyond 2^52). A frame of no
//   message, or of one the parser marks unsupported, prints "N frame_index".
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <string>

#include "qsmf/hal/host/candump_log.hpp"
#include "qsmf/hal/host/dbc.hpp"

namespace {

using namespace qsmf::hal;

std::string hex(const uint8_t* d, size_t n) {
  std::string s;
  char b[4];
  for (size_t i = 0; i < n; ++i) {
    snprintf(b, sizeof b, "%02X", d[i]);
    s += b;
  }
  return s;
}

std::string num(double v) {
  char b[40];
  snprintf(b, sizeof b, "%.17g", v);
  return b;
}

void describe(const Dbc& dbc) {
  for (const DbcMessage& m : dbc.messages) {
    const uint64_t id = m.id.extended ? (uint64_t(m.id.id) | 0x80000000u) : m.id.id;
    printf("M\t%s\t%" PRIu64 "\t%u\t%d\t%d\t%zu\n", m.name.c_str(), id, unsigned(m.len),
           m.fd ? 1 : 0, m.unsupported.empty() ? 0 : 1, m.signals.size());
    for (const DbcSignalDef& d : m.signals) {
      const DbcSignal& s = d.signal;
      std::string mux = "-";
      if (s.mux == MuxRole::multiplexor) mux = "M";
      if (s.mux == MuxRole::multiplexed) mux = std::to_string(s.mux_value);
      printf("S\t%s\t%s\t%u\t%u\t%d\t%d\t%d\t%s\t%s\t%s\t%s\t%s\t%s\n", m.name.c_str(),
             d.name.c_str(), unsigned(s.start_bit), unsigned(s.length),
             s.order == ByteOrder::intel ? 1 : 0, s.is_signed ? 1 : 0, int(s.type), mux.c_str(),
             num(s.factor).c_str(), num(s.offset).c_str(), num(s.min).c_str(), num(s.max).c_str(),
             d.unit.c_str());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool want_describe = false, want_format = false;
  const char* path = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--describe")
      want_describe = true;
    else if (a == "--format")
      want_format = true;
    else
      path = argv[i];
  }
  if (path == nullptr) {
    fprintf(stderr, "usage: %s [--describe | --format] FILE.dbc < frames\n", argv[0]);
    return 2;
  }
  Dbc dbc;
  std::string err;
  if (!load_dbc(path, dbc, err)) {
    fprintf(stderr, "%s\n", err.c_str());
    return 1;
  }
  if (want_format) {
    fputs(format_dbc(dbc).c_str(), stdout);
    return 0;
  }
  if (want_describe) {
    describe(dbc);
    return 0;
  }
  std::string line;
  size_t index = 0;
  while (std::getline(std::cin, line)) {
    CanFrame f;
    const LogParse p = parse_frame(line, f);
    if (!p.ok()) {
      fprintf(stderr, "frame %zu: %s: %s\n", index, line.c_str(), to_string(p.error));
      return 1;
    }
    const DbcMessage* m = dbc.find(FrameId{f.id, f.extended});
    if (m == nullptr || !m->unsupported.empty() || f.len != m->len || f.fd != m->fd) {
      printf("N\t%zu\n", index++);
      continue;
    }
    for (const DbcSignalDef& d : m->signals) {
      DbcSource src;
      src.id = m->id;
      src.len = m->len;
      src.fd = m->fd;
      src.value = d.signal;
      if (d.signal.mux == MuxRole::multiplexed)
        src.multiplexor = m->signals[size_t(m->multiplexor)].signal;
      if (!selects(src, f)) continue;
      const uint64_t raw = extract_raw(d.signal, f.data);
      const double phys = to_physical(d.signal, raw);
      uint8_t packed[64] = {};
      insert_raw(d.signal, raw, packed);
      std::string re = "-";
      const bool integer = d.signal.type == SignalType::integer;
      const double n = raw_number(d.signal, raw);
      if (phys == phys && d.signal.factor != 0 &&
          (!integer || (n < 4503599627370496.0 && n > -4503599627370496.0))) {
        DbcSignal unranged = d.signal;  // the raw value back, not clamped to [min|max]
        unranged.min = unranged.max = 0;
        bool sat = false;
        char b[24];
        snprintf(b, sizeof b, "%016" PRIX64, from_physical(unranged, phys, sat));
        re = b;
      }
      printf("V\t%zu\t%s\t%016" PRIX64 "\t%s\t%d\t%s\t%s\n", index, d.name.c_str(), raw,
             num(phys).c_str(), in_range(d.signal, phys) ? 1 : 0, hex(packed, m->len).c_str(),
             re.c_str());
    }
    ++index;
  }
  return 0;
}
