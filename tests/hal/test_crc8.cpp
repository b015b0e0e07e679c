// CRC8H2F: the catalogue check value, the data ID, and the Hamming distance claimed in crc8.hpp.
#include <gtest/gtest.h>

#include "qsmf/hal/crc8.hpp"

namespace {
using namespace qsmf::hal;

TEST(Crc8, CatalogueCheckValue) {
  // CRC-8/AUTOSAR in the reveng catalogue: check = 0xDF over "123456789".
  const uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8(msg, sizeof msg), 0xDF);
  static_assert(detail::crc8_table.v[1] == crc8_poly, "table entry 1 is the polynomial");
}

TEST(Crc8, EmptyInputIsInitXorOut) {
  EXPECT_EQ(crc8(nullptr, 0), uint8_t(crc8_init ^ crc8_xorout));
}

TEST(Crc8, TableMatchesBitwiseDefinition) {
  for (unsigned b = 0; b < 256; ++b) {
    unsigned r = crc8_init ^ b;
    for (int k = 0; k < 8; ++k) r = (r & 0x80u) ? ((r << 1) ^ crc8_poly) & 0xFFu : (r << 1) & 0xFFu;
    const uint8_t byte = uint8_t(b);
    EXPECT_EQ(crc8(&byte, 1), uint8_t(r ^ crc8_xorout)) << "byte 0x" << std::hex << b;
  }
}

TEST(Crc8, DataIdChangesTheCrc) {
  const uint8_t p[7] = {1, 2, 3, 4, 5, 6, 7};
  const uint8_t a = frame_crc8(crc_data_id(0x100, false), p, 7);
  // Every other 11-bit identifier gives a different CRC for the same payload? Not guaranteed for
  // an 8-bit CRC (2048 ids, 256 values), but the identifiers of one system must differ: check ours
  // and that the extended flag is part of the ID.
  EXPECT_NE(a, frame_crc8(crc_data_id(0x110, false), p, 7));
  EXPECT_NE(a, frame_crc8(crc_data_id(0x200, false), p, 7));
  EXPECT_NE(a, frame_crc8(crc_data_id(0x100, true), p, 7));
  // Identifiers differing in one bit always change it (the CRC detects every 1-bit error).
  for (int bit = 0; bit < 29; ++bit)
    EXPECT_NE(a, frame_crc8(crc_data_id(0x100u ^ (1u << bit), false), p, 7)) << bit;
}

// Exhaustive: every 1-, 2- and 3-bit error in the 96-bit codeword (32 data-ID bits, 56 payload
// bits, 8 CRC bits) changes the syndrome, i.e. Hamming distance >= 4, as crc8.hpp claims.
TEST(Crc8, HammingDistanceFourOver96BitCodeword) {
  // The CRC is affine: crc(m ^ e) ^ crc(m) depends on e only. Precompute the syndrome of each
  // single-bit error, then check every XOR of up to three of them is non-zero.
  uint8_t base[11] = {0x00, 0x01, 0x00, 0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77};
  const uint8_t c0 = crc8(base, 11);
  uint8_t syn[96];
  for (int i = 0; i < 88; ++i) {
    uint8_t m[11];
    for (int k = 0; k < 11; ++k) m[k] = base[k];
    m[i / 8] = uint8_t(m[i / 8] ^ (0x80u >> (i % 8)));
    syn[i] = uint8_t(crc8(m, 11) ^ c0);
  }
  for (int i = 0; i < 8; ++i) syn[88 + i] = uint8_t(1u << i);  // an error in the CRC byte itself
  long combos = 0;
  for (int a = 0; a < 96; ++a) {
    ASSERT_NE(syn[a], 0) << a;
    for (int b = a + 1; b < 96; ++b) {
      ASSERT_NE(syn[a] ^ syn[b], 0) << a << "," << b;
      for (int c = b + 1; c < 96; ++c) {
        ASSERT_NE(syn[a] ^ syn[b] ^ syn[c], 0) << a << "," << b << "," << c;
        ++combos;
      }
    }
  }
  EXPECT_EQ(combos, 96L * 95 * 94 / 6);
}

}  // namespace
