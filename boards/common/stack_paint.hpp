#pragma once
// Stack high-water mark: the reset handler paints the whole main stack with a pattern before
// main(); stack_used() later finds the deepest word that was overwritten.
#include <stdint.h>

extern "C" uint32_t __stack_limit[];  // lowest address of the stack (linker script)
extern "C" uint32_t __stack_top[];    // initial SP

namespace qsmf::board {

constexpr uint32_t stack_paint = 0xA5C3A5C3u;

inline uint32_t stack_used() {
  const uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == stack_paint) ++p;
  return uint32_t(uintptr_t(__stack_top) - uintptr_t(p));
}

inline uint32_t stack_size() { return uint32_t(uintptr_t(__stack_top) - uintptr_t(__stack_limit)); }

}  // namespace qsmf::board
