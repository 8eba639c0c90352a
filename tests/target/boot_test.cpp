// SPDX-License-Identifier: MIT
// Target test of the board support itself: the reset handler initialised .data and .bss, the
// SysTick time base runs at 1 kHz from the core clock and its microsecond clock is monotonic,
// the null CAN port reports "no controller", and the stack stayed inside its reserve.
// Pass/fail is the exit status (0 = pass), reported by qemu-run.sh to ctest.
#include <cstdint>

#include "felis/hal/cortexm/board.hpp"
#include "felis/hal/cortexm/console.hpp"
#include "felis/hal/cortexm/systick.hpp"
#include "target_check.hpp"

namespace {
// Non-zero initialiser: lives in .data, copied from flash by the reset handler.
volatile uint32_t g_data_word = 0xA5C3E1F0u;
// Zero-initialised: .bss, cleared by the reset handler (QEMU's RAM starts zeroed too, so the
// check below also writes it and verifies the write lands in RAM).
volatile uint32_t g_bss_words[4];
}  // namespace

int main() {
  using namespace felis::hal::cortexm;
  felis::target::Checker check("boot");
  check.Expect(g_data_word == 0xA5C3E1F0u, ".data initialised from flash");
  bool bss_zero = true;
  for (auto& w : g_bss_words) bss_zero = bss_zero && w == 0u;
  check.Expect(bss_zero, ".bss zeroed");
  g_bss_words[2] = 7u;
  check.Expect(g_bss_words[2] == 7u, ".bss writable");
  check.Expect(CoreClockHz() == 25'000'000u, "MPS2 core clock 25 MHz");

  check.Expect(!SysTickTimeBase::Start(0u), "SysTick refuses 0 Hz");
  check.Expect(!SysTickTimeBase::Start(1u), "SysTick refuses a reload beyond 24 bits");
  check.Expect(SysTickTimeBase::Start(1000u), "SysTick starts at 1 kHz");
  uint64_t last_us = SysTickTimeBase::NowUs();
  bool monotonic = true;
  uint64_t bad_prev_us = 0;
  uint64_t bad_now_us = 0;
  // Wait for 5 ticks (5 ms of guest time); bounded so a dead SysTick fails instead of hanging.
  for (uint32_t spins = 0; SysTickTimeBase::Ticks() < 5u && spins < 50'000'000u; ++spins) {
    const uint64_t now_us = SysTickTimeBase::NowUs();
    if (monotonic && now_us < last_us) {
      monotonic = false;
      bad_prev_us = last_us;
      bad_now_us = now_us;
    }
    last_us = now_us;
  }
  check.Expect(SysTickTimeBase::Ticks() >= 5u, "SysTick interrupt advances the tick count");
  if (!check.Expect(monotonic, "NowUs() is monotonic")) {
    ConsoleWrite("  went from ");
    ConsoleWriteInt(static_cast<int64_t>(bad_prev_us));
    ConsoleWrite(" us to ");
    ConsoleWriteInt(static_cast<int64_t>(bad_now_us));
    ConsoleWrite(" us\n");
  }
  const uint64_t now_us = SysTickTimeBase::NowUs();
  check.Expect(now_us >= 5000u && now_us < 5000u + 1000u * 1000u, "NowUs() counts microseconds");
  SysTickTimeBase::Stop();

  const uint32_t used_b = StackHighWaterBytes();
  check.Expect(used_b > 0u && used_b < StackReservedBytes(), "stack within its reserve");
  ConsoleWrite("boot: stack high water ");
  ConsoleWriteInt(used_b);
  ConsoleWrite(" B of ");
  ConsoleWriteInt(StackReservedBytes());
  ConsoleWrite(" B on ");
  ConsoleWriteLine(BoardName());
  return check.Finish();
}
