// SPDX-License-Identifier: MIT
// Harness self-test: an integer division by zero must trap (BoardInit sets CCR.DIV_0_TRP) and
// end in the fault report with status 99, instead of silently yielding 0 as the reset
// configuration of ARMv7-M would.
#include <cstdint>

volatile int32_t g_numerator = 1000;
volatile int32_t g_denominator = 0;
volatile int32_t g_sink = 0;

int main() {
  g_sink = g_numerator / g_denominator;
  return 0;  // not reached when the trap works: expect_status.cmake wants 99
}
