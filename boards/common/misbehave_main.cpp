// Firmware that misbehaves on purpose, so tests/boards can prove the qemu runner turns each
// failure into a failed test with a clear message instead of a hang or a silent pass.
//   QSMF_MISBEHAVE=1  HardFault (an undefined instruction: faults on every core and board)
//   QSMF_MISBEHAVE=2  hangs (spins forever without output)
//   QSMF_MISBEHAVE=3  exits 0 without printing anything
#include <stdint.h>

#include "semihosting.hpp"

int main() {
#if QSMF_MISBEHAVE == 1
  __builtin_trap();  // udf
#elif QSMF_MISBEHAVE == 2
  volatile uint32_t spin = 0;
  for (;;) spin = spin + 1u;
#endif
  return 0;
}
