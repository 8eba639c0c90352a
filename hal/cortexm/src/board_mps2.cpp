// SPDX-License-Identifier: MIT
// Board support for QEMU's ARM MPS2 AN385 (Cortex-M3) and AN386 (Cortex-M4F) FPGA images
// (ARM DAI 0385D / 0386C): fixed 25 MHz system clock, CMSDK peripherals. The only difference
// handled here, the FPU, comes from the build (FELIS_BOARD_HAS_FPU, set by the toolchain).
#include <cstdint>

#include "felis/hal/cortexm/board.hpp"
#include "felis/hal/cortexm/console.hpp"
#include "felis/hal/cortexm/imu.hpp"
#include "felis/hal/cortexm/semihosting.hpp"

namespace felis::hal::cortexm {
namespace {

constexpr uint32_t kCoreClockHz = 25'000'000u;  // MPS2 FPGA SYSCLK; no PLL to program
volatile uint32_t& Scb(uintptr_t address) {
  return *reinterpret_cast<volatile uint32_t*>(address);
}
constexpr uintptr_t kScbCcr = 0xE000ED14u;    // configuration and control
constexpr uintptr_t kScbShcsr = 0xE000ED24u;  // system handler control and state
constexpr uintptr_t kScbCpacr = 0xE000ED88u;  // coprocessor access control
constexpr uint32_t kCcrDiv0Trap = 1u << 4;
constexpr uint32_t kShcsrFaultsEnable = (1u << 16) | (1u << 17) | (1u << 18);  // Mem, Bus, Usage
constexpr uint32_t kCpacrCp10Cp11Full = 0xFu << 20;

}  // namespace

uint32_t CoreClockHz() {
  return kCoreClockHz;
}

const char* BoardName() {
  return FELIS_BOARD_NAME;
}

void BoardInit() {
  if (FELIS_BOARD_HAS_FPU) {
    // FP is for board code only (the firmware core is integer-only); enable CP10/CP11 so a
    // stray FP instruction does not fault. Lazy stacking stays on (reset default).
    Scb(kScbCpacr) |= kCpacrCp10Cp11Full;
    asm volatile("dsb\n isb" ::: "memory");
  }
  // An integer division by zero is a bug: trap it (UsageFault) instead of returning 0, and
  // report the configurable faults separately rather than escalating to HardFault.
  Scb(kScbCcr) |= kCcrDiv0Trap;
  Scb(kScbShcsr) |= kShcsrFaultsEnable;
  ConsoleInit();
}

ImuDevice* BoardImu() {
  return nullptr;  // the IMU is a node on the bus (the simulator's, under QEMU)
}

void BoardExit(int status) {
  semihost::Exit(status);
}

}  // namespace felis::hal::cortexm
