// SPDX-License-Identifier: MIT
// SysTick (ARMv7-M B3.3): 24-bit down-counter on the core clock, interrupt at each wrap.
#include "felis/hal/cortexm/systick.hpp"

#include "felis/hal/cortexm/board.hpp"

namespace felis::hal::cortexm {
namespace {

volatile uint32_t& Reg(uintptr_t address) {
  return *reinterpret_cast<volatile uint32_t*>(address);
}
constexpr uintptr_t kCtrl = 0xE000E010u;
constexpr uintptr_t kLoad = 0xE000E014u;
constexpr uintptr_t kVal = 0xE000E018u;
constexpr uintptr_t kScbIcsr = 0xE000ED04u;  // interrupt control and state
constexpr uint32_t kIcsrPendStSet = 1u << 26;
constexpr uint32_t kCtrlEnable = 1u << 0;
constexpr uint32_t kCtrlTickInt = 1u << 1;
constexpr uint32_t kCtrlCoreClock = 1u << 2;
constexpr uint32_t kMaxReload = 0x00FFFFFFu;

volatile uint32_t g_ticks = 0;
uint32_t g_cycles_per_tick = 0;
uint32_t g_us_per_tick = 0;

}  // namespace

bool SysTickTimeBase::Start(uint32_t tick_rate_hz) {
  if (tick_rate_hz == 0u) return false;
  const uint32_t cycles = CoreClockHz() / tick_rate_hz;
  if (cycles == 0u || cycles - 1u > kMaxReload) return false;
  Reg(kCtrl) = 0u;
  g_ticks = 0u;
  g_cycles_per_tick = cycles;
  g_us_per_tick = 1'000'000u / tick_rate_hz;
  Reg(kLoad) = cycles - 1u;
  Reg(kVal) = 0u;
  Reg(kCtrl) = kCtrlEnable | kCtrlTickInt | kCtrlCoreClock;
  // VAL reads 0 (= the end of a period) until the first reload, one clock after enabling;
  // wait for it so time starts at 0 rather than at one full tick.
  for (uint32_t spins = 0; Reg(kVal) == 0u && spins < cycles; ++spins) {
  }
  return true;
}

void SysTickTimeBase::Stop() {
  Reg(kCtrl) = 0u;
}

uint32_t SysTickTimeBase::Ticks() {
  return g_ticks;
}

uint64_t SysTickTimeBase::NowUs() {
  uint32_t start = 0;
  uint32_t ticks = 0;
  uint32_t val = 0;
  // The counter can wrap (and reload) before its interrupt is taken: a few cycles on silicon,
  // longer under QEMU. Read VAL twice around the pending bit: if the tick is pending, or VAL
  // went up between the reads (it counts down), the wrap happened and the ISR has not counted
  // it yet, so count it here and use the post-wrap value. Repeat if the ISR ran meanwhile.
  do {
    start = g_ticks;
    ticks = start;
    const uint32_t val_before = Reg(kVal);
    const bool pending = (Reg(kScbIcsr) & kIcsrPendStSet) != 0u;
    const uint32_t val_after = Reg(kVal);
    if (pending || val_after > val_before) {
      ++ticks;
      val = val_after;
    } else {
      val = val_before;
    }
  } while (g_ticks != start);
  const uint32_t elapsed_cycles = g_cycles_per_tick - 1u - val;
  const uint64_t sub_us = static_cast<uint64_t>(elapsed_cycles) * g_us_per_tick / g_cycles_per_tick;
  return static_cast<uint64_t>(ticks) * g_us_per_tick + sub_us;
}

void SysTickTimeBase::OnTickIsr() {
  g_ticks = g_ticks + 1u;
}

}  // namespace felis::hal::cortexm

extern "C" void SysTick_Handler() {
  felis::hal::cortexm::SysTickTimeBase::OnTickIsr();
}
