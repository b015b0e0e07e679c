#pragma once
// Arm MPS2 with the AN386 FPGA image: Cortex-M4 with FPv4-SP (qemu-system-arm -M mps2-an386).
#include "board_description.hpp"

namespace qsmf::board {

inline constexpr BoardDescription this_board{
    .name = "mps2-an386",
    .core = "cortex-m4f",
    .cpu_hz = 25000000u,
    .systick_hz = 25000000u,
    .flash = {0x00000000u, 4u << 20},
    .ram = {0x20000000u, 4u << 20},
    .fpu_single = true,
    .stack_bytes = 8u << 10,
};

#if !defined(__ARM_FP) || !(__ARM_FP & 4)
#error "mps2-an386 firmware must be built for the FPU (QSMF_MCU=cortex-m4f)"
#endif

}  // namespace qsmf::board
