/* BBC micro:bit v1 (nRF51822, Cortex-M0): 256 KB flash, 16 KB RAM.
   Must match boards/microbit/board.hpp; the startup code checks it. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
__stack_size = 4K;
INCLUDE sections.ld
