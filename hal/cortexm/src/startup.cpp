// SPDX-License-Identifier: MIT
// Reset handler and fault reporting for every felis Cortex-M image (ARMv7-M, ARM DDI 0403E,
// B1.5 "exception model"). The hardware loads SP from vector 0 (= __stack_top, see
// toolchain/ld/sections.ld) and jumps here in thread mode, privileged, on the main stack.
#include <cstdint>

#include "felis/hal/cortexm/board.hpp"
#include "felis/hal/cortexm/console.hpp"

extern "C" {
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, __stack_bottom, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
[[noreturn]] void Reset_Handler();
[[noreturn]] void FaultReport(const uint32_t* frame, uint32_t exc_return);
}
int main();

namespace felis::hal::cortexm {
namespace {
constexpr uint32_t kStackPaint = 0xC0FFEE55u;
constexpr uint32_t kFaultExitStatus = 99;
}  // namespace

uint32_t StackReservedBytes() {
  return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&__stack_top) -
                               reinterpret_cast<uintptr_t>(&__stack_bottom));
}

uint32_t StackHighWaterBytes() {
  const uint32_t* p = &__stack_bottom;
  while (p < &__stack_top && *p == kStackPaint) ++p;
  return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&__stack_top) -
                               reinterpret_cast<uintptr_t>(p));
}

}  // namespace felis::hal::cortexm

extern "C" void Reset_Handler() {
  // Paint the unused stack (below our own frame) for StackHighWaterBytes().
  uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (volatile uint32_t* p = &__stack_bottom; p < sp - 16; ++p)
    *p = felis::hal::cortexm::kStackPaint;
  for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  felis::hal::cortexm::BoardInit();
  // Static constructors: the image's own objects are constexpr/constant-initialised; this runs
  // whatever the toolchain still emits (none allocate: check_image.sh gates that).
  for (auto ctor = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();
  felis::hal::cortexm::BoardExit(main());
}

// Prints the stacked exception frame (r0-r3, r12, lr, pc, xpsr) and the fault status, then
// exits with status 99 so a faulting test fails with a diagnosable message.
extern "C" void FaultReport(const uint32_t* frame, uint32_t exc_return) {
  using namespace felis::hal::cortexm;
  uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  const uint32_t cfsr = *reinterpret_cast<volatile uint32_t*>(0xE000ED28u);
  const uint32_t hfsr = *reinterpret_cast<volatile uint32_t*>(0xE000ED2Cu);
  ConsoleWrite("FAULT: exception ");
  ConsoleWriteInt(ipsr & 0x1FFu);
  ConsoleWrite(" pc=");
  ConsoleWriteHex(frame[6]);
  ConsoleWrite(" lr=");
  ConsoleWriteHex(frame[5]);
  ConsoleWrite(" cfsr=");
  ConsoleWriteHex(cfsr);
  ConsoleWrite(" hfsr=");
  ConsoleWriteHex(hfsr);
  ConsoleWrite(" exc_return=");
  ConsoleWriteHex(exc_return);
  ConsoleWrite("\n");
  BoardExit(static_cast<int>(kFaultExitStatus));
}

// All faults share one naked entry that finds the stacked frame (MSP or PSP by EXC_RETURN
// bit 2) and tail-calls FaultReport.
extern "C" __attribute__((naked)) void Fault_Handler() {
  asm volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "mov r1, lr\n"
      "b FaultReport\n");
}
