#pragma once
// DbcOutput: an output message described by a DBC instead of qsmf's own output frame, so a node
// can publish the filtered value in the layout a vehicle's or robot's other ECUs already read.
// The filtered value goes into one signal, optionally the derivative into another, the
// out_status bits (protocol.hpp) into a status signal and a rolling counter (+1 mod 2^length per
// frame) into a counter signal; every other bit of the payload is 0. Values are clamped to the
// signal's [min|max] (when it has one) and raw range, and the clamp is reported as saturation.
// Freestanding and allocation-free; the node's --emit-dbc writes the matching BO_ (dbc.hpp).
#include <stdint.h>

#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/dbc_signal.hpp"
#include "qsmf/hal/protocol.hpp"

namespace qsmf::hal {

struct DbcOutput {
  FrameId id{};
  uint8_t len = 8;       // payload length: 0..8, or an FD length with fd
  bool fd = false;       // send as a CAN FD frame
  uint8_t fd_flags = 0;  // fd_brs: switch the bit rate for the data phase
  DbcSignal value{};
  bool has_derivative = false;
  DbcSignal derivative{};
  bool has_status = false;
  DbcSignal status{};  // an unsigned integer signal of at least 4 bits: the out_status bits
  bool has_counter = false;
  DbcSignal counter{};  // an unsigned integer signal of 1..32 bits
};

namespace dbc_detail {
constexpr bool usable_output_signal(const DbcSignal& s, unsigned len) {
  return layout_fits(s, len) && s.mux == MuxRole::none && s.factor != 0 && s.factor == s.factor &&
         s.offset == s.offset && s.factor - s.factor == 0 && s.offset - s.offset == 0;
}
constexpr bool unsigned_int(const DbcSignal& s, unsigned min_bits, unsigned max_bits) {
  return s.type == SignalType::integer && !s.is_signed && s.length >= min_bits &&
         s.length <= max_bits && s.factor == 1 && s.offset == 0;
}
}  // namespace dbc_detail

// nullptr, or what is wrong.
constexpr const char* setup_error(const DbcOutput& o) {
  if (!o.id.id_valid_for_format()) return "output identifier out of range for its format";
  if (o.fd ? !is_fd_len(o.len) : o.len > can_max_len)
    return "output length is not a CAN (FD) length";
  if (!dbc_detail::usable_output_signal(o.value, o.len))
    return "the output value signal does not fit its message, is multiplexed, or has factor 0";
  if (o.has_derivative && !dbc_detail::usable_output_signal(o.derivative, o.len))
    return "the output derivative signal does not fit its message, is multiplexed, or has factor 0";
  if (o.has_status && !(dbc_detail::usable_output_signal(o.status, o.len) &&
                        dbc_detail::unsigned_int(o.status, 4, 64)))
    return "the output status signal must be an unsigned integer of at least 4 bits, factor 1, "
           "offset 0";
  if (o.has_counter && !(dbc_detail::usable_output_signal(o.counter, o.len) &&
                         dbc_detail::unsigned_int(o.counter, 1, 32)))
    return "the output counter signal must be an unsigned integer of 1 to 32 bits, factor 1, "
           "offset 0";
  return nullptr;
}

// One output frame. saturated is set when value or derivative had to be clamped.
constexpr CanFrame encode(const DbcOutput& o, double value, double derivative, uint8_t status,
                          uint32_t counter, bool& saturated) {
  CanFrame f{};
  f.id = o.id.id;
  f.extended = o.id.extended;
  f.fd = o.fd;
  f.fd_flags = o.fd ? o.fd_flags : uint8_t(0);
  f.len = o.len;
  encode_physical(o.value, value, f.data, saturated);
  if (o.has_derivative) encode_physical(o.derivative, derivative, f.data, saturated);
  if (o.has_status) insert_raw(o.status, status, f.data);
  if (o.has_counter) insert_raw(o.counter, counter, f.data);
  return f;
}

}  // namespace qsmf::hal
