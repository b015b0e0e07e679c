#pragma once
// A frame identifier as people and the node's config read it: "0x100" for an 11-bit identifier
// (at least 3 hex digits), "0x00000100" for a 29-bit one (exactly 8), the digit count saying the
// format as in candump. The node's messages and summary, and the config the sim writes, use it.
// Freestanding: the text lives in the returned value, no allocation.
#include <stdint.h>

#include "qsmf/hal/protocol.hpp"

namespace qsmf::hal {

struct FrameIdText {
  char text[11] = {};  // "0x", up to 8 digits, NUL
  constexpr const char* c_str() const { return text; }
};

constexpr FrameIdText frame_id_text(FrameId id) {
  int digits = id.extended ? 8 : 3;
  while (digits < 8 && (id.id >> (4 * digits)) != 0) ++digits;  // an id beyond its format
  FrameIdText t;
  t.text[0] = '0';
  t.text[1] = 'x';
  for (int i = 0; i < digits; ++i)
    t.text[2 + i] = "0123456789ABCDEF"[(id.id >> (4 * (digits - 1 - i))) & 0xFu];
  return t;
}

}  // namespace qsmf::hal
