#pragma once
// Why a decoder refuses a frame (Reject), and the one table that says, per reason, how it is
// named and counted everywhere: the short key of the node's summary, its --stats key and status
// counter (StatusCounter::rejected_<key>), and the sentence for people. The node, its stats
// writer, the fault tests and the unit tests all read this table; nothing else spells a reason.
#include <stdint.h>

#include "qsmf/hal/protocol.hpp"

namespace qsmf::hal {

enum class Reject : uint8_t {
  none = 0,
  wrong_id,      // not the identifier this decoder consumes
  wrong_format,  // RTR, error frame, CAN FD, or 11/29-bit format mismatch
  wrong_length,  // payload length is not the layout's
  bad_crc,       // CRC-8 (with data ID) mismatch
  repeated,      // alive counter equal to the previous one: repeated or replayed frame
  out_of_range,  // value outside its plausible range
};
inline constexpr uint8_t reject_reason_count = 7;  // including none

struct RejectReason {
  Reject value;
  const char* key;        // "crc": the summary's word; --stats writes to_string(counter)
  StatusCounter counter;  // the node-status counter that counts it: rejected_<key>
  const char* text;       // what went wrong, for messages
};

// Every reason, in Reject's order (none is not a reason: row r - 1 is Reject r).
inline constexpr RejectReason reject_reasons[reject_reason_count - 1] = {
    {Reject::wrong_id, "id", StatusCounter::rejected_id, "wrong identifier"},
    {Reject::wrong_format, "format", StatusCounter::rejected_format,
     "wrong frame format (RTR, error, FD or 11/29-bit mismatch)"},
    {Reject::wrong_length, "length", StatusCounter::rejected_length, "wrong payload length"},
    {Reject::bad_crc, "crc", StatusCounter::rejected_crc, "CRC-8 mismatch"},
    {Reject::repeated, "repeated", StatusCounter::rejected_repeated, "alive counter repeated"},
    {Reject::out_of_range, "range", StatusCounter::rejected_range, "value out of range"},
};

namespace detail {
constexpr bool reject_rows_in_order() {
  for (uint8_t i = 0; i + 1u < reject_reason_count; ++i)
    if (uint8_t(reject_reasons[i].value) != i + 1u) return false;
  return true;
}
}  // namespace detail
static_assert(detail::reject_rows_in_order(), "reject_reasons: row r - 1 must be Reject r");

// The row of a reason; r must not be none.
constexpr const RejectReason& reject_reason(Reject r) { return reject_reasons[uint8_t(r) - 1u]; }

// The reason a status counter counts; none for a counter of something else.
constexpr Reject reject_counted_by(StatusCounter c) {
  for (const RejectReason& r : reject_reasons)
    if (r.counter == c) return r.value;
  return Reject::none;
}

constexpr const char* to_string(Reject r) {
  if (r == Reject::none) return "accepted";
  if (uint8_t(r) >= reject_reason_count) return "unknown reject reason";
  return reject_reason(r).text;
}

}  // namespace qsmf::hal
