#pragma once
// BoardDescription: what firmware needs to know about a board, as constants (clocks, memories,
// FPU). Each board directory defines `qsmf::board::this_board` in its board.hpp; the startup code
// checks it against the linker script's memory regions, so the two cannot drift apart silently.
#include <stdint.h>

namespace qsmf::board {

struct Memory {
  uint32_t origin;
  uint32_t size;
};

struct BoardDescription {
  const char* name;     // as qemu-system-arm -M calls it
  const char* core;     // cortex-m4f, cortex-m3, cortex-m0
  uint32_t cpu_hz;      // core clock on the real board
  uint32_t systick_hz;  // SysTick with CLKSOURCE = 1 (processor clock), as qemu models it
  Memory flash;         // code (on mps2 a ZBT SSRAM standing in for flash)
  Memory ram;
  bool fpu_single;       // FPv4-SP: float in hardware, double in software
  uint32_t stack_bytes;  // what the linker script reserves for the main stack
};

// Instructions per SysTick tick under qemu -icount shift=0 (1 instruction = 1 ns of virtual
// time), times 2 so that 16 MHz boards (62.5 instructions a tick) stay integral.
constexpr uint32_t twice_instructions_per_tick(const BoardDescription& b) {
  return uint32_t(2000000000u / b.systick_hz);
}

}  // namespace qsmf::board
