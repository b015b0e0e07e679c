// Fuzz target: the DBC reader (qsmf/hal/host/dbc.hpp) and the freestanding signal decoding it
// feeds (dbc_signal.hpp, dbc_source.hpp).
//
// Input: the whole input is the DBC text; its bytes are also reused as frame payloads.
// Invariants:
//   - parse_dbc either succeeds or fails with "fuzz.dbc:<line>: <what>", the line inside the
//     text, and the output untouched;
//   - a parsed file holds only what the format allows: valid identifiers, classical lengths
//     (or FD lengths for FD messages), every signal inside its message, IEEE signals of 32/64
//     bits, a multiplexor index that points at the "M" signal;
//   - format_dbc of it parses again and formats to the same text (the writer is a fixed point);
//   - every signal of a supported message either resolves (and then DbcDecoder's own setup
//     check agrees) or is refused with a reason; decoding payloads made of the input bytes never
//     yields a selected value outside in_range(), and re-inserting each raw value reproduces it.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/host/dbc.hpp"

namespace {

using namespace qsmf::hal;

size_t count_lines(std::string_view t) {
  size_t n = 1;
  for (char c : t) n += c == '\n';
  return n;
}

size_t line_of(const std::string& err, const std::string& file) {
  if (err.rfind(file + ":", 0) != 0) return 0;
  size_t i = file.size() + 1, n = 0;
  bool any = false;
  while (i < err.size() && err[i] >= '0' && err[i] <= '9') {
    n = n * 10 + size_t(err[i] - '0');
    ++i;
    any = true;
  }
  return any && i + 1 < err.size() && err[i] == ':' && err[i + 1] == ' ' ? n : 0;
}

void check_message(const DbcMessage& m) {
  FUZZ_CHECK(m.id.id_valid_for_format(), "message %s: identifier %u out of range", m.name.c_str(),
             unsigned(m.id.id));
  FUZZ_CHECK(m.fd ? is_fd_len(m.len) : m.len <= can_max_len, "message %s: length %u",
             m.name.c_str(), unsigned(m.len));
  FUZZ_CHECK(!m.name.empty(), "a message without a name");
  for (const DbcSignalDef& d : m.signals) {
    FUZZ_CHECK(layout_fits(d.signal, m.len), "%s.%s does not fit", m.name.c_str(), d.name.c_str());
    FUZZ_CHECK(d.line >= m.line, "%s.%s: signal line before its message", m.name.c_str(),
               d.name.c_str());
  }
  if (m.multiplexor >= 0) {
    FUZZ_CHECK(size_t(m.multiplexor) < m.signals.size(), "multiplexor index out of range");
    FUZZ_CHECK(m.signals[size_t(m.multiplexor)].signal.mux == MuxRole::multiplexor,
               "multiplexor index is not the M signal");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string file = "fuzz.dbc";
  Dbc dbc;
  dbc.nodes.push_back("untouched");
  std::string err;
  if (!parse_dbc(text, file, dbc, err)) {
    const size_t line = line_of(err, file);
    FUZZ_CHECK(line >= 1 && line <= count_lines(text), "error names line %zu of %zu: %s", line,
               count_lines(text), err.c_str());
    FUZZ_CHECK(err.size() > file.size() + 4, "an error that says nothing: %s", err.c_str());
    FUZZ_CHECK(dbc.nodes.size() == 1 && dbc.messages.empty(), "a failed parse wrote its output");
    return 0;
  }
  for (const DbcMessage& m : dbc.messages) check_message(m);

  const std::string once = format_dbc(dbc);
  Dbc again;
  FUZZ_CHECK(parse_dbc(once, "again.dbc", again, err), "own output does not parse: %s\n%s",
             err.c_str(), once.c_str());
  FUZZ_CHECK(format_dbc(again) == once, "format_dbc is not a fixed point");

  size_t budget = 64;  // resolved signals per input: keeps one execution short
  for (const DbcMessage& m : dbc.messages) {
    if (!m.unsupported.empty()) continue;
    for (const DbcSignalDef& d : m.signals) {
      if (budget-- == 0) return 0;
      DbcSource src;
      std::string why;
      const std::string spec = m.name + "." + d.name;
      if (!resolve_signal(dbc, spec, "", src, why)) {
        FUZZ_CHECK(!why.empty(), "%s refused without a reason", spec.c_str());
        continue;
      }
      DbcDecoder dec(src);
      FUZZ_CHECK(dec.setup_error() == nullptr, "%s resolved but the decoder refuses it: %s",
                 spec.c_str(), dec.setup_error());
      CanFrame f;
      f.id = src.id.id;
      f.extended = src.id.extended;
      f.fd = src.fd;
      f.len = src.len;
      for (size_t off = 0; off < 3; ++off) {
        for (size_t i = 0; i < f.len; ++i) f.data[i] = size ? data[(i * 7 + off * 13) % size] : 0;
        const DbcReading r = dec.decode(f);
        FUZZ_CHECK(r.ok() || r.reject == Reject::out_of_range,
                   "%s: a well-formed frame rejected (%d)", spec.c_str(), int(r.reject));
        if (r.selected)
          FUZZ_CHECK(in_range(src.value, r.value), "%s: selected value out of range", spec.c_str());
        const uint64_t raw = extract_raw(src.value, f.data);
        uint8_t copy[64];
        std::memcpy(copy, f.data, sizeof copy);
        insert_raw(src.value, raw, copy);
        FUZZ_CHECK(std::memcmp(copy, f.data, f.len) == 0,
                   "%s: re-inserting the raw value changed the frame", spec.c_str());
        bool sat = false;
        (void)from_physical(src.value, to_physical(src.value, raw), sat);  // no UB for any value
      }
    }
  }
  return 0;
}
