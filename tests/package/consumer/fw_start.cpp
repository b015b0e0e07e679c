// The firmware consumer's whole runtime for mps2-an386 (Cortex-M4F) under qemu: a vector table,
// a reset handler (FPU on, .data copied, .bss zeroed) and semihosting for the result line and
// the exit code. Linked with -nostdlib: any call into libc, libm or a heap would not link. GCC
// may emit memcpy/memset for struct copies even in freestanding code (its documented
// requirement of a freestanding environment), so they are here; -fno-tree-loop-distribute-
// patterns keeps their loops from being turned back into calls to themselves.
#include <stdint.h>

#include "consumer.hpp"

extern "C" {
void* memcpy(void* dst, const void* src, unsigned n) {
  auto* d = static_cast<unsigned char*>(dst);
  const auto* s = static_cast<const unsigned char*>(src);
  while (n-- != 0u) *d++ = *s++;
  return dst;
}
void* memset(void* dst, int v, unsigned n) {
  auto* d = static_cast<unsigned char*>(dst);
  while (n-- != 0u) *d++ = static_cast<unsigned char>(v);
  return dst;
}
extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];
void consumer_reset();
}

namespace {

uint32_t semihost(uint32_t op, const void* arg) {
  register uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

char* put_hex(char* p, uint32_t v) {
  for (int s = 28; s >= 0; s -= 4) *p++ = "0123456789abcdef"[(v >> s) & 0xFu];
  return p;
}

char* put_dec(char* p, uint32_t v) {
  char tmp[10];
  int n = 0;
  do {
    tmp[n++] = char('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  while (n > 0) *p++ = tmp[--n];
  return p;
}

char* put(char* p, const char* s) {
  while (*s != 0) *p++ = *s++;
  return p;
}

using Handler = void (*)();

}  // namespace

__attribute__((section(".vectors"), used))
const Handler consumer_vectors[2] = {reinterpret_cast<Handler>(__stack_top), consumer_reset};

extern "C" void consumer_reset() {
  *reinterpret_cast<volatile uint32_t*>(0xE000ED88u) |= 0xFu << 20;  // CPACR: CP10, CP11 on
  asm volatile("dsb\n\tisb" ::: "memory");
  for (uint32_t *s = __data_load, *d = __data_start; d < __data_end;) *d++ = *s++;
  for (uint32_t* p = __bss_start; p < __bss_end;) *p++ = 0;

  const ConsumerResult r = consumer_run();
  char line[96];
  char* p = put(line, "consumer fnv=0x");
  p = put_hex(p, r.fnv);
  p = put(p, " frames=");
  p = put_dec(p, r.frames);
  p = put(p, r.step_settled ? " settled=1\n" : " settled=0\n");
  *p = 0;
  semihost(0x04, line);  // SYS_WRITE0
  const uint32_t code = r.step_settled && r.frames > 0u ? 0u : 1u;
  const uint32_t args[2] = {0x20026u, code};  // SYS_EXIT_EXTENDED, ADP_Stopped_ApplicationExit
  semihost(0x20, args);
  for (;;) {}
}
