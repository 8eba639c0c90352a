// SPDX-License-Identifier: MIT
// SysTick time base: a 1 kHz (configurable) interrupt counting milliseconds since Start(),
// plus the sub-millisecond part read from the SysTick current-value register. This is the
// board's monotonic clock; the firmware's control loop is clocked by IMU samples, the time
// base only timestamps them and drives timeouts.
#pragma once

#include <cstdint>

namespace felis::hal::cortexm {

class SysTickTimeBase {
 public:
  // Programs SysTick from the core clock (CoreClockHz()) for tick_rate_hz interrupts and
  // enables it. Returns false if the reload value does not fit SysTick's 24 bits.
  static bool Start(uint32_t tick_rate_hz);
  static void Stop();
  // Ticks since Start() (wraps after 2^32 ticks, ~49.7 days at 1 kHz).
  static uint32_t Ticks();
  // Microseconds since Start(), monotonic (consistent even if the tick interrupt is pending).
  static uint64_t NowUs();
  // Called by SysTick_Handler only.
  static void OnTickIsr();
};

}  // namespace felis::hal::cortexm
