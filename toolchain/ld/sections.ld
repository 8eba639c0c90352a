/* SPDX-License-Identifier: MIT */
/* felis Cortex-M section layout, shared by the per-board scripts (which define MEMORY FLASH/RAM
 * and felis_stack_bytes, then INCLUDE this file).
 * RAM layout, low to high: [stack][.data][.bss][heap = 0 bytes]. The stack sits at the bottom
 * of RAM so an overflow runs off the start of RAM into unmapped memory and faults instead of
 * silently overwriting .data/.bss. The heap is zero-size by construction and no `end`/`_end`
 * symbol exists, so no sbrk implementation can link. */
ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector ORIGIN(FLASH) : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  /* Unwind index entries of the (exception-free) code; kept so nothing references a missing
   * section, the gate still forbids the unwinder itself. */
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_bottom = .;
    . += felis_stack_bytes;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH
  _sidata = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  .heap (NOLOAD) : { __heap_start = .; __heap_end = .; } > RAM

  /* Everything that only an OS loader, a heap or dynamic linking would want. */
  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) *(.ARM.attributes.dummy) }

  .ARM.attributes 0 : { *(.ARM.attributes) }
}

ASSERT(__heap_end == __heap_start, "felis: the heap must be zero bytes")
ASSERT(__stack_top - __stack_bottom >= felis_stack_bytes, "felis: stack region too small")
_estack = __stack_top;
