#pragma once
// FNV-1a over the little-endian bytes of 32-bit words: the checksum a firmware reports over its
// outputs, and the host test recomputes over the records it read back.
#include <stdint.h>

namespace qsmf::board {

struct Fnv {
  uint32_t h = 0x811C9DC5u;
  void add(uint32_t w) {
    for (int i = 0; i < 4; ++i) h = (h ^ ((w >> (8 * i)) & 0xFFu)) * 0x01000193u;
  }
};

}  // namespace qsmf::board
