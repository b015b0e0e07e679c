// Cortex-M startup shared by every board: vector table, reset handler (FPU on, .data copied,
// .bss zeroed, stack painted, constructors run, main called) and fault handlers that report
// over semihosting and exit non-zero, so that a fault fails the test instead of hanging qemu.
#include <stdint.h>

#include "board.hpp"
#include "semihosting.hpp"
#include "stack_paint.hpp"
#include "text.hpp"

extern "C" {
extern uint32_t __data_start[], __data_end[], __data_load[];
extern uint32_t __bss_start[], __bss_end[];
extern uint32_t __flash_origin[], __flash_length[], __ram_origin[], __ram_length[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
// The application's main(); C++ may not call main by name, so bind a second name to its symbol.
int qsmf_application_main() __asm__("main");
void qsmf_reset_handler();
void qsmf_fault_handler();
void qsmf_fault_report(const uint32_t* frame);
void qsmf_unexpected_handler();
}

namespace {

using Handler = void (*)();

// The address of a linker symbol, hidden from the optimiser: it may assume that no object lives
// at address 0 and fold a comparison with __flash_origin (which is 0 on these boards).
uintptr_t address(const void* p) {
  uintptr_t v = uintptr_t(p);
  asm("" : "+r"(v));
  return v;
}

[[noreturn]] void fail(const char* what) {
  qsmf::board::Line{}.str("QSMF-FW-FAULT ").str(what).emit();
  qsmf::board::semihosting::exit(3);
}

}  // namespace

// Exception numbers 1..15 of ARMv6-M/ARMv7-M; the boards' peripheral interrupts stay disabled.
__attribute__((section(".vectors"), used)) const Handler qsmf_vectors[16] = {
    reinterpret_cast<Handler>(__stack_top),
    qsmf_reset_handler,
    qsmf_unexpected_handler,  // NMI
    qsmf_fault_handler,       // HardFault
    qsmf_fault_handler,       // MemManage
    qsmf_fault_handler,       // BusFault
    qsmf_fault_handler,       // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    qsmf_unexpected_handler,  // SVCall
    qsmf_unexpected_handler,  // DebugMonitor
    nullptr,
    qsmf_unexpected_handler,  // PendSV
    qsmf_unexpected_handler,  // SysTick (its interrupt is never enabled)
};

extern "C" void qsmf_reset_handler() {
#if defined(__ARM_FP)
  // CPACR: full access to CP10 and CP11, before any floating-point instruction runs.
  *reinterpret_cast<volatile uint32_t*>(0xE000ED88u) |= 0xFu << 20;
  asm volatile("dsb\n\tisb" ::: "memory");
#endif
  for (uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (uint32_t* p = __bss_start; p < __bss_end;) *p++ = 0;
  // Paint the stack below this frame (the reset handler's own few words stay unpainted).
  uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = __stack_limit; p < sp - 8;) *p++ = qsmf::board::stack_paint;
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();

  constexpr auto& b = qsmf::board::this_board;
  if (address(__flash_origin) != b.flash.origin || address(__flash_length) != b.flash.size ||
      address(__ram_origin) != b.ram.origin || address(__ram_length) != b.ram.size ||
      qsmf::board::stack_size() != b.stack_bytes)
    fail("linker script memory does not match the board description");
  const int rc = qsmf_application_main();
  qsmf::board::semihosting::exit(uint32_t(rc));
}

// Naked: at entry MSP points at the exception frame (r0 r1 r2 r3 r12 lr pc xpsr); hand it on.
extern "C" __attribute__((naked)) void qsmf_fault_handler() {
  asm volatile("mrs r0, msp\n\tb qsmf_fault_report");
}

extern "C" __attribute__((used)) void qsmf_fault_report(const uint32_t* frame) {
  qsmf::board::Line l;
  l.str("QSMF-FW-FAULT HardFault").kx("pc", frame[6]).kx("lr", frame[5]);
#if !defined(__ARM_ARCH_6M__)
  // Configurable Fault Status and HardFault Status (ARMv7-M only; ARMv6-M has neither).
  l.kx("CFSR", *reinterpret_cast<volatile uint32_t*>(0xE000ED28u))
      .kx("HFSR", *reinterpret_cast<volatile uint32_t*>(0xE000ED2Cu));
#endif
  l.emit();
  qsmf::board::semihosting::exit(3);
}

extern "C" void qsmf_unexpected_handler() { fail("unexpected exception"); }
