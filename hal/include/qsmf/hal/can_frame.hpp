#pragma once
// qsmf::hal::CanFrame: a CAN / CAN FD frame as plain data, usable on a microcontroller (only the
// compiler's <stdint.h>/<stddef.h>). The identifier is kept WITHOUT flag bits; the flags are
// separate booleans so that nobody has to remember which mask goes with which flag. pack_can_id()
// and unpack_can_id() convert to and from the Linux can_id word (the same bits candump prints).
#include <stddef.h>
#include <stdint.h>

namespace qsmf::hal {

inline constexpr uint32_t sff_mask = 0x000007FFu;  // 11-bit standard identifier
inline constexpr uint32_t eff_mask = 0x1FFFFFFFu;  // 29-bit extended identifier
// Bits of the Linux can_id word (linux/can.h ABI; fixed by the kernel, repeated here because
// the freestanding HAL cannot include a Linux header).
inline constexpr uint32_t eff_flag = 0x80000000u;
inline constexpr uint32_t rtr_flag = 0x40000000u;
inline constexpr uint32_t err_flag = 0x20000000u;
// CAN FD flags (canfd_frame.flags; candump prints them as the hex digit after "##").
inline constexpr uint8_t fd_brs = 0x01u;  // bit-rate switch
inline constexpr uint8_t fd_esi = 0x02u;  // error state indicator

inline constexpr uint8_t can_max_len = 8;
inline constexpr uint8_t canfd_max_len = 64;

struct CanFrame {
  uint32_t id = 0;        // 11-bit (extended == false) or 29-bit identifier, no flag bits
  bool extended = false;  // 29-bit identifier
  bool rtr = false;       // remote transmission request (classical CAN only; no data)
  bool error = false;     // error frame (id holds the CAN_ERR_* class bits, data the details)
  bool fd = false;        // CAN FD frame (len up to 64)
  uint8_t fd_flags = 0;   // fd_brs | fd_esi, only meaningful when fd
  uint8_t len = 0;        // payload length: 0..8, or an FD length 0..8,12,16,20,24,32,48,64
  uint8_t data[canfd_max_len] = {};

  // The identifier's valid range for its format.
  constexpr bool id_valid() const { return id <= (extended ? eff_mask : sff_mask); }
};

// True for the nine FD lengths above 8 as well as 0..8 (the DLC codes 9..15 map to 12..64).
constexpr bool is_fd_len(uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

// The frame is well formed: id fits its format, len fits classical or FD, no data with RTR,
// no RTR with FD.
constexpr bool is_well_formed(const CanFrame& f) {
  if (f.error) return f.id <= eff_mask && f.len <= can_max_len && !f.fd;
  if (!f.id_valid()) return false;
  if (f.fd) return !f.rtr && is_fd_len(f.len);
  return f.len <= can_max_len;
}

// Linux can_id word: id | EFF | RTR | ERR.
constexpr uint32_t pack_can_id(const CanFrame& f) {
  uint32_t w = f.id & (f.extended || f.error ? eff_mask : sff_mask);
  if (f.extended) w |= eff_flag;
  if (f.rtr) w |= rtr_flag;
  if (f.error) w |= err_flag;
  return w;
}
constexpr void unpack_can_id(uint32_t w, CanFrame& f) {
  f.extended = (w & eff_flag) != 0;
  f.rtr = (w & rtr_flag) != 0;
  f.error = (w & err_flag) != 0;
  f.id = w & (f.extended || f.error ? eff_mask : sff_mask);
}

// Little-endian (Intel, as DBC "@1") field access. Callers check the frame length first; these
// never look at len.
constexpr uint16_t load_u16_le(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
constexpr uint32_t load_u24_le(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16);
}
constexpr uint32_t load_u32_le(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
// Two's complement sign extension without implementation-defined conversions.
constexpr int32_t load_i24_le(const uint8_t* p) {
  const uint32_t u = load_u24_le(p);
  return (u & 0x800000u) != 0 ? int32_t(u) - int32_t(0x1000000) : int32_t(u);
}
constexpr int16_t load_i16_le(const uint8_t* p) {
  const uint16_t u = load_u16_le(p);
  return (u & 0x8000u) != 0 ? int16_t(int32_t(u) - 0x10000) : int16_t(u);
}
constexpr int32_t load_i32_le(const uint8_t* p) {
  const uint32_t u = load_u32_le(p);
  return (u & 0x80000000u) != 0 ? -int32_t(~u) - 1 : int32_t(u);
}

constexpr void store_u16_le(uint8_t* p, uint16_t v) {
  p[0] = uint8_t(v & 0xFFu);
  p[1] = uint8_t(v >> 8);
}
constexpr void store_u24_le(uint8_t* p, uint32_t v) {
  p[0] = uint8_t(v & 0xFFu);
  p[1] = uint8_t((v >> 8) & 0xFFu);
  p[2] = uint8_t((v >> 16) & 0xFFu);
}
constexpr void store_u32_le(uint8_t* p, uint32_t v) {
  p[0] = uint8_t(v & 0xFFu);
  p[1] = uint8_t((v >> 8) & 0xFFu);
  p[2] = uint8_t((v >> 16) & 0xFFu);
  p[3] = uint8_t(v >> 24);
}
// v must be in [-2^23, 2^23 - 1]; the low 24 bits of its two's complement are stored.
constexpr void store_i24_le(uint8_t* p, int32_t v) { store_u24_le(p, uint32_t(v) & 0xFFFFFFu); }
constexpr void store_i16_le(uint8_t* p, int16_t v) { store_u16_le(p, uint16_t(v)); }
constexpr void store_i32_le(uint8_t* p, int32_t v) { store_u32_le(p, uint32_t(v)); }

inline constexpr int32_t i24_max = 0x7FFFFF;
inline constexpr int32_t i24_min = -0x800000;

}  // namespace qsmf::hal
