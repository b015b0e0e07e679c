#pragma once
// The qsmf wire protocol: default identifiers, frame lengths, byte layouts, scales and status bits.
// hal/PROTOCOL.md documents every byte; hal/qsmf.dbc describes the same frames for real tools
// (python3-canmatrix, cantools, SavvyCAN). All multi-byte fields are little-endian (DBC "@1").
#include <stdint.h>

namespace qsmf::hal {

// A frame identifier and its format. The node's config assigns identifiers per channel; these
// defaults are the ones hal/qsmf.dbc names.
struct FrameId {
  uint32_t id = 0;
  bool extended = false;
  constexpr bool id_valid_for_format() const { return id <= (extended ? 0x1FFFFFFFu : 0x7FFu); }
  friend constexpr bool operator==(FrameId a, FrameId b) {
    return a.id == b.id && a.extended == b.extended;
  }
};

inline constexpr FrameId default_encoder_id{0x100, false};
inline constexpr FrameId default_ultrasonic_id{0x110, false};
inline constexpr FrameId default_encoder_angle_out_id{0x200, false};
inline constexpr FrameId default_encoder_velocity_out_id{0x201, false};
inline constexpr FrameId default_ultrasonic_out_id{0x210, false};
inline constexpr FrameId default_node_status_id{0x700, false};

// ---- EncoderRaw: sensor -> node, 8 bytes --------------------------------------------------------
//  0..3  count      uint32  raw encoder count, wraps 0xFFFFFFFF -> 0
//  4..5  timestamp  uint16  sensor's own clock in us, wraps every 65.536 ms
//  6     alive      uint8   +1 (mod 256) per frame sent
//  7     crc        uint8   CRC8H2F over data ID + bytes 0..6
namespace encoder_layout {
inline constexpr uint8_t len = 8;
inline constexpr uint8_t count = 0;
inline constexpr uint8_t timestamp = 4;
inline constexpr uint8_t alive = 6;
inline constexpr uint8_t crc = 7;
}  // namespace encoder_layout

// ---- UltrasonicRaw: sensor -> node, 6 bytes -----------------------------------------------------
//  0..1  echo       uint16  round-trip echo time in us; 0xFFFF = no echo within the period
//  2..3  timestamp  uint16  sensor's own clock in us, wraps every 65.536 ms
//  4     alive      uint8   +1 (mod 256) per frame sent
//  5     crc        uint8   CRC8H2F over data ID + bytes 0..4
namespace ultrasonic_layout {
inline constexpr uint8_t len = 6;
inline constexpr uint8_t echo = 0;
inline constexpr uint8_t timestamp = 2;
inline constexpr uint8_t alive = 4;
inline constexpr uint8_t crc = 5;
}  // namespace ultrasonic_layout
inline constexpr uint16_t no_echo = 0xFFFF;

// ---- Output frames: node -> consumer, 8 bytes (EncoderAngleOut, EncoderVelocityOut,
// UltrasonicOut share the layout; only the scales differ) -------------------------------------
//  0..2  value       int24   filtered value x1, scaled (see OutputKind)
//  3..5  derivative  int24   filtered derivative x2, scaled
//  6     bits 0..3   status  out_status bits
//        bits 4..7   alive   +1 (mod 16) per frame published
//  7     crc         uint8   CRC8H2F over data ID + bytes 0..6
// Why 24 bits each and a 4-bit counter: value + derivative + status + counter + CRC must fit 8
// bytes at a resolution finer than the sensors'. int24 at 0.001 deg covers +-8388 deg (23 turns)
// and at 0.01 deg/s +-83886 deg/s; two int16 would give +-327 deg at 0.01 deg, too little for a
// joint or a motor. A 4-bit alive counter (as AUTOSAR E2E profiles 1/2 use) still detects runs
// of up to 14 lost frames, and the consumer sees the CRC per frame anyway.
namespace output_layout {
inline constexpr uint8_t len = 8;
inline constexpr uint8_t value = 0;
inline constexpr uint8_t derivative = 3;
inline constexpr uint8_t status_alive = 6;
inline constexpr uint8_t crc = 7;
}  // namespace output_layout

namespace out_status {
// The output holds: an input frame since the previous output was rejected (decoder), or this
// step's sample was refused (the filter's own check, or "no echo" configured as no sample).
inline constexpr uint8_t rejected = 0x1;
// No valid input arrived within the channel's stale timeout; value/derivative are the held state.
inline constexpr uint8_t stale = 0x2;
// The filter state saturated (fixed point) or value/derivative were clipped to the int24 range.
inline constexpr uint8_t saturated = 0x4;
// Input frames were lost (alive-counter gap) since the previous output.
inline constexpr uint8_t lost = 0x8;
}  // namespace out_status

enum class OutputKind : uint8_t {
  encoder_angle = 0,     // value: angle, 0.001 deg; derivative: velocity, 0.01 deg/s
  encoder_velocity = 1,  // value: velocity, 0.01 deg/s; derivative: acceleration, 0.1 deg/s^2
  ultrasonic = 2,        // value: distance, 0.001 cm; derivative: velocity, 0.001 cm/s
  scaled = 3,            // a DBC channel's output in this layout, at the LSBs its config sets
  dbc_message = 4,       // a DBC channel's output in a DBC-described message (dbc_output.hpp)
};

struct OutputScale {
  double value_lsb;       // physical units per LSB of the value field
  double derivative_lsb;  // physical units per LSB of the derivative field
};
constexpr OutputScale output_scale(OutputKind k) {
  switch (k) {
    case OutputKind::encoder_angle: return {0.001, 0.01};
    case OutputKind::encoder_velocity: return {0.01, 0.1};
    case OutputKind::ultrasonic: return {0.001, 0.001};
    case OutputKind::scaled:       // per channel (DbcChannel's value_lsb, derivative_lsb):
    case OutputKind::dbc_message:  // no scale of the kind itself
      return {0.0, 0.0};
  }
  return {1.0, 1.0};
}

// ---- NodeStatus: node -> consumer, 8 bytes, multiplexed by counter -----------------------------
//  0     counter  uint8   which counter (StatusCounter): the multiplexor
//  1     channel  uint8   channel index, 0xFF = the whole node
//  2..5  value    uint32  the counter; wraps, so consumers take differences mod 2^32
//  6     alive    uint8   +1 (mod 256) per status frame
//  7     crc      uint8   CRC8H2F over data ID + bytes 0..6
namespace status_layout {
inline constexpr uint8_t len = 8;
inline constexpr uint8_t counter = 0;
inline constexpr uint8_t channel = 1;
inline constexpr uint8_t value = 2;
inline constexpr uint8_t alive = 6;
inline constexpr uint8_t crc = 7;
}  // namespace status_layout
inline constexpr uint8_t status_channel_node = 0xFF;

enum class StatusCounter : uint8_t {
  frames_in = 0,          // frames read on consumed identifiers (accepted + rejected)
  frames_out = 1,         // output frames published
  rejected_id = 2,        // frames on an identifier no channel consumes
  rejected_format = 3,    // wrong frame format: RTR, error frame, FD, or 11/29-bit mismatch
  rejected_length = 4,    // wrong payload length
  rejected_crc = 5,       // CRC-8 mismatch
  rejected_repeated = 6,  // alive counter did not advance (repeated or replayed frame)
  rejected_range = 7,     // value out of its plausible range
  lost = 8,               // frames missing according to alive-counter gaps
  bus_errors = 9,         // CAN error frames received
  rx_overflow = 10,       // frames the kernel dropped (SO_RXQ_OVFL)
  tx_dropped = 11,        // output frames dropped after bounded ENOBUFS retries
  filter_rejected = 12,   // samples the filter refused or "no echo" held
  saturated = 13,         // steps in which the filter saturated or the output was clipped
  stale = 14,             // stale outputs published
  uptime_s = 15,          // seconds since the node started
};
inline constexpr uint8_t status_counter_count = 16;

// The name of every status counter, in StatusCounter's order (row i is counter i). The node's
// --stats keys for rejections are these names (reject.hpp); hal/qsmf.dbc spells them CamelCase.
struct StatusCounterName {
  StatusCounter value;
  const char* name;
};
inline constexpr StatusCounterName status_counter_names[status_counter_count] = {
    {StatusCounter::frames_in, "frames_in"},
    {StatusCounter::frames_out, "frames_out"},
    {StatusCounter::rejected_id, "rejected_id"},
    {StatusCounter::rejected_format, "rejected_format"},
    {StatusCounter::rejected_length, "rejected_length"},
    {StatusCounter::rejected_crc, "rejected_crc"},
    {StatusCounter::rejected_repeated, "rejected_repeated"},
    {StatusCounter::rejected_range, "rejected_range"},
    {StatusCounter::lost, "lost"},
    {StatusCounter::bus_errors, "bus_errors"},
    {StatusCounter::rx_overflow, "rx_overflow"},
    {StatusCounter::tx_dropped, "tx_dropped"},
    {StatusCounter::filter_rejected, "filter_rejected"},
    {StatusCounter::saturated, "saturated"},
    {StatusCounter::stale, "stale"},
    {StatusCounter::uptime_s, "uptime_s"},
};

namespace detail {
constexpr bool status_rows_in_order() {
  for (uint8_t i = 0; i < status_counter_count; ++i)
    if (uint8_t(status_counter_names[i].value) != i) return false;
  return true;
}
}  // namespace detail
static_assert(detail::status_rows_in_order(), "status_counter_names: row i must be counter i");

constexpr const char* to_string(StatusCounter c) {
  return uint8_t(c) < status_counter_count ? status_counter_names[uint8_t(c)].name : "unknown";
}

}  // namespace qsmf::hal
