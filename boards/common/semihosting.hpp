#pragma once
// Arm semihosting (bkpt 0xab): text and files on the host and the exit code, through the
// debugger or qemu -semihosting. The only I/O the emulated boards have; no newlib, no heap.
#include <stddef.h>
#include <stdint.h>

namespace qsmf::board::semihosting {

inline uint32_t call(uint32_t op, const void* arg) {
  register uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

inline void write0(const char* s) { call(0x04, s); }  // SYS_WRITE0: a NUL-terminated string

// SYS_OPEN for writing ("wb" is mode 5); returns a handle, or -1.
inline int open_write(const char* path) {
  size_t len = 0;
  while (path[len] != 0) ++len;
  const uint32_t args[3] = {uint32_t(uintptr_t(path)), 5u, uint32_t(len)};
  return int(call(0x01, args));
}

// SYS_WRITE; true when every byte was written.
inline bool write(int handle, const void* data, size_t n) {
  const uint32_t args[3] = {uint32_t(handle), uint32_t(uintptr_t(data)), uint32_t(n)};
  return call(0x05, args) == 0;
}

inline bool close(int handle) {
  const uint32_t args[1] = {uint32_t(handle)};
  return call(0x02, args) == 0;
}

// SYS_EXIT_EXTENDED: the host process (qemu) exits with `code`.
[[noreturn]] inline void exit(uint32_t code) {
  const uint32_t args[2] = {0x20026u /* ADP_Stopped_ApplicationExit */, code};
  call(0x20, args);
  for (;;) {}
}

}  // namespace qsmf::board::semihosting
