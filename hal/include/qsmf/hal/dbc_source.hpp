#pragma once
// DbcSource and DbcDecoder: where one DBC signal arrives (the message's identifier, format and
// length, the multiplexor that selects the signal, an optional rolling counter in the same
// message) and the decoder that reads it from frames without trusting them. Plain data and
// allocation-free, like the qsmf decoders in decode.hpp, with the same check order and reasons:
//   identifier -> format (RTR, error frame, CAN FD or classical as the DBC says, 11/29-bit)
//   -> length (exactly the DBC's) -> rolling counter (a repeat is rejected, a gap counts lost
//   frames) -> multiplexor (a frame whose multiplexor selects another signal is accepted but
//   carries no value for this one) -> value (NaN, infinite or outside [min, max]: out_of_range).
// The counter is checked before the multiplexor because a sender counts every frame of the
// message, whichever signals it carries.
#include <stdint.h>

#include "qsmf/detail/fixed_math.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/dbc_signal.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/rolling_counter.hpp"

namespace qsmf::hal {

struct DbcSource {
  FrameId id{};
  uint8_t len = 8;    // the message's length (BO_ size): frames must have exactly this many bytes
  bool fd = false;    // CAN FD (BA_ "VFrameFormat" ..._CAN_FD): frames must be FD, else classical
  DbcSignal value{};  // the signal to read; value.mux == multiplexed needs the multiplexor
  DbcSignal multiplexor{};
  bool has_counter = false;
  DbcSignal counter{};  // an unsigned integer signal of 1..32 bits
};

// nullptr, or what is wrong with the description (the hosted parser only makes good ones; a
// hand-written one for firmware is checked here).
constexpr const char* setup_error(const DbcSource& s) {
  if (!s.id.id_valid_for_format()) return "identifier out of range for its format";
  if (s.fd ? !is_fd_len(s.len) : s.len > can_max_len)
    return "message length is not a CAN (FD) length";
  if (!layout_fits(s.value, s.len)) return "the signal does not fit the message";
  if (!(s.value.factor == s.value.factor) || !(s.value.offset == s.value.offset))
    return "the signal's factor or offset is NaN";
  // A hand-set range (DbcRange, or firmware's own) that no value could pass.
  if (!(s.value.min <= s.value.max)) return "the signal's range has min > max or a NaN bound";
  if (s.value.mux == MuxRole::multiplexed) {
    if (s.multiplexor.mux != MuxRole::multiplexor || s.multiplexor.type != SignalType::integer ||
        !layout_fits(s.multiplexor, s.len))
      return "a multiplexed signal needs the message's integer multiplexor";
  }
  if (s.has_counter) {
    if (s.counter.type != SignalType::integer || s.counter.is_signed || s.counter.length > 32 ||
        !layout_fits(s.counter, s.len))
      return "the counter must be an unsigned integer signal of 1 to 32 bits in the message";
    if (s.counter.mux == MuxRole::multiplexed) return "the counter must not be multiplexed";
  }
  return nullptr;
}

struct DbcReading {
  Reject reject = Reject::none;
  uint32_t lost = 0;      // frames lost just before this one (rolling-counter gap)
  bool selected = false;  // accepted and the multiplexor selects the signal: value is a reading
  double value = 0.0;     // physical value (only when selected)
  constexpr bool ok() const { return reject == Reject::none; }
};

// Everything but the counter: identifier, format, length. (Stateless.)
constexpr Reject check_frame(const CanFrame& f, const DbcSource& s) {
  if (f.error) return Reject::wrong_format;
  if (f.id != s.id.id) return Reject::wrong_id;
  if (f.extended != s.id.extended || f.rtr || f.fd != s.fd) return Reject::wrong_format;
  if (f.len != s.len) return Reject::wrong_length;
  return Reject::none;
}

// Does the frame's multiplexor select the signal? (Frame already checked.)
constexpr bool selects(const DbcSource& s, const CanFrame& f) {
  return s.value.mux != MuxRole::multiplexed ||
         extract_raw(s.multiplexor, f.data) == s.value.mux_value;
}

class DbcDecoder {
 public:
  constexpr explicit DbcDecoder(const DbcSource& s)
      : src_(s), counter_(s.has_counter ? s.counter.length : 8u) {}

  constexpr const char* setup_error() const { return hal::setup_error(src_); }

  constexpr DbcReading decode(const CanFrame& f) {
    DbcReading r;
    r.reject = check_frame(f, src_);
    if (r.ok() && src_.has_counter &&
        !counter_.accept(uint32_t(extract_raw(src_.counter, f.data)), r.lost))
      r.reject = Reject::repeated;
    if (r.ok() && selects(src_, f)) {
      r.value = decode_physical(src_.value, f.data);
      if (in_range(src_.value, r.value))
        r.selected = true;
      else
        r.reject = Reject::out_of_range;
    }
    counters_.count(r.reject, r.lost);
    if (r.ok() && !r.selected) qsmf::detail::sat_inc(not_selected_);
    return r;
  }

  constexpr void reset() { counter_.reset(); }
  constexpr const DbcSource& source() const { return src_; }
  constexpr const DecodeCounters& counters() const { return counters_; }
  // Accepted frames whose multiplexor selected another signal (included in counters().accepted).
  constexpr uint32_t not_selected() const { return not_selected_; }

 private:
  DbcSource src_;
  RollingCounter<> counter_;
  DecodeCounters counters_{};
  uint32_t not_selected_ = 0;
};

}  // namespace qsmf::hal
