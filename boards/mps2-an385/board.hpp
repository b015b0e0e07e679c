#pragma once
// Arm MPS2 with the AN385 FPGA image: Cortex-M3, no FPU (qemu-system-arm -M mps2-an385).
#include "board_description.hpp"

namespace qsmf::board {

inline constexpr BoardDescription this_board{
    .name = "mps2-an385",
    .core = "cortex-m3",
    .cpu_hz = 25000000u,
    .systick_hz = 25000000u,
    .flash = {0x00000000u, 4u << 20},
    .ram = {0x20000000u, 4u << 20},
    .fpu_single = false,
    .stack_bytes = 8u << 10,
};

#if defined(__ARM_FP)
#error "mps2-an385 is a Cortex-M3 without FPU (QSMF_MCU=cortex-m3)"
#endif

}  // namespace qsmf::board
