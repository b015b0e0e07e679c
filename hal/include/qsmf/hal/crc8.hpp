#pragma once
// CRC-8 for the qsmf frames: AUTOSAR "CRC8H2F" (polynomial 0x2F, init 0xFF, final XOR 0xFF,
// no reflection; check value 0xDF over "123456789"), the CRC of AUTOSAR E2E profile 2.
//
// Why 0x2F and not SAE J1850's 0x1D: x^8+x^5+x^3+x^2+x+1 has (x+1) as a factor, so it detects
// every odd number of flipped bits, and its Hamming distance is 4 up to 119 data bits: every 1-,
// 2- and 3-bit error in our 96-bit codeword (4 data-ID bytes + 7 payload bytes + CRC) is
// detected. 0x1D has HD 3 at that length (tests/hal/crc_hamming_distance.py computes both;
// tests/hal/test_decode.cpp flips every 1, 2 and 3 bits of a frame).
//
// Data ID: the CRC starts with the frame's CAN identifier (4 bytes little-endian, bit 31 set for a
// 29-bit ID) although those bytes are not in the payload. A frame that is valid for one ID but
// arrives on another (a misconfigured sender, a bit error in the arbitration field that CAN's own
// CRC missed) fails the check, as AUTOSAR's data ID does.
#include <stddef.h>
#include <stdint.h>

namespace qsmf::hal {

inline constexpr uint8_t crc8_poly = 0x2F;
inline constexpr uint8_t crc8_init = 0xFF;
inline constexpr uint8_t crc8_xorout = 0xFF;

namespace detail {
struct Crc8Table {
  uint8_t v[256];
};
constexpr Crc8Table make_crc8_table() {
  Crc8Table t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned r = i;
    for (int b = 0; b < 8; ++b)
      r = (r & 0x80u) != 0 ? ((r << 1) ^ crc8_poly) & 0xFFu : (r << 1) & 0xFFu;
    t.v[i] = uint8_t(r);
  }
  return t;
}
// 256 bytes of read-only data (flash on a microcontroller).
inline constexpr Crc8Table crc8_table = make_crc8_table();
}  // namespace detail

// Continue a CRC over n more bytes. crc is the running register (not XORed out).
constexpr uint8_t crc8_update(uint8_t crc, const uint8_t* p, size_t n) {
  for (size_t i = 0; i < n; ++i) crc = detail::crc8_table.v[uint8_t(crc ^ p[i])];
  return crc;
}

// Plain CRC8H2F of n bytes.
constexpr uint8_t crc8(const uint8_t* p, size_t n) {
  return uint8_t(crc8_update(crc8_init, p, n) ^ crc8_xorout);
}

// The data-ID word of a frame: the identifier, bit 31 set for 29-bit identifiers.
constexpr uint32_t crc_data_id(uint32_t id, bool extended) {
  return extended ? (id | 0x80000000u) : id;
}

// CRC of a qsmf frame: data ID (4 bytes LE) then the payload bytes that precede the CRC byte.
constexpr uint8_t frame_crc8(uint32_t data_id, const uint8_t* payload, size_t n) {
  const uint8_t idb[4] = {uint8_t(data_id & 0xFFu), uint8_t((data_id >> 8) & 0xFFu),
                          uint8_t((data_id >> 16) & 0xFFu), uint8_t(data_id >> 24)};
  return uint8_t(crc8_update(crc8_update(crc8_init, idb, 4), payload, n) ^ crc8_xorout);
}

}  // namespace qsmf::hal
