/* mps2-an385 (Cortex-M3): ZBT SSRAM1 at 0 holds the image (the board's flash), SSRAM2/3 the data.
   Must match boards/mps2-an385/board.hpp; the startup code checks it. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
__stack_size = 8K;
INCLUDE sections.ld
