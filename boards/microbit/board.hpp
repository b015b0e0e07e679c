#pragma once
// BBC micro:bit v1: nRF51822, Cortex-M0 without FPU (qemu-system-arm -M microbit). qemu clocks
// the core and SysTick at 16 MHz, so one tick is 62.5 instructions under -icount shift=0.
#include "board_description.hpp"

namespace qsmf::board {

inline constexpr BoardDescription this_board{
    .name = "microbit",
    .core = "cortex-m0",
    .cpu_hz = 16000000u,
    .systick_hz = 16000000u,
    .flash = {0x00000000u, 256u << 10},
    .ram = {0x20000000u, 16u << 10},
    .fpu_single = false,
    .stack_bytes = 4u << 10,
};

#if defined(__ARM_FP) || !defined(__ARM_ARCH_6M__)
#error "microbit firmware must be built for the Cortex-M0 (QSMF_MCU=cortex-m0)"
#endif

}  // namespace qsmf::board
