#pragma once
// SysTick as a free-running 24-bit down-counter on the processor clock. Under qemu
// -icount shift=0 every instruction takes 1 ns of virtual time, so tick counts are instruction
// counts divided by (1e9 / systick_hz): deterministic, unlike wall time.
#include <stdint.h>

namespace qsmf::board::systick {

struct Regs {
  volatile uint32_t csr, rvr, cvr, calib;
};
inline Regs& regs() { return *reinterpret_cast<Regs*>(0xE000E010u); }

constexpr uint32_t mask = 0x00FFFFFFu;

inline void start() {
  regs().rvr = mask;
  regs().cvr = 0;     // any write clears it; the counter reloads from RVR
  regs().csr = 0x5u;  // ENABLE | CLKSOURCE (processor clock); no interrupt
}

inline uint32_t now() { return regs().cvr; }

// Ticks from `earlier` to `later` readings (the counter counts down; one wrap at most).
inline uint32_t elapsed(uint32_t earlier, uint32_t later) { return (earlier - later) & mask; }

}  // namespace qsmf::board::systick
