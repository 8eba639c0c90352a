/* SPDX-License-Identifier: MIT */
/* QEMU ARM MPS2 an385 (Cortex-M3). QEMU maps 4 MB ZBT SSRAM at 0x00000000 (code, loaded from
 * the ELF: our "flash") and 4 MB at 0x20000000 (data). The regions below are deliberately the
 * size of a small real part (256 KB flash, 64 KB RAM, STM32F4/LM3S class) so an image that
 * would not fit one fails the link here too; the size report compares use against the
 * project's budget (64 KB flash, 8 KB RAM). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
/* Main stack reserve; overridable with -Wl,--defsym=felis_stack_bytes=N. The build fails if
 * the computed worst case (size_report.py) exceeds it. */
PROVIDE(felis_stack_bytes = 2048);
INCLUDE sections.ld
