// SPDX-License-Identifier: MIT
// felis-fw-selftest.elf: boots, validates the policy table embedded in flash, runs the
// controller self-test (self_test.hpp), prints one result line on UART0 and exits with a
// status (0 pass, 1 self-test failure, 2 bad table). The flight image (flight_main.cpp) runs
// the same controller on the board's CAN frame port instead.
#include <cstdint>

#include "felis/fw/qtable.hpp"
#include "felis/hal/cortexm/board.hpp"
#include "felis/hal/cortexm/console.hpp"
#include "felis/hal/cortexm/default_policy.hpp"
#include "felis/hal/cortexm/systick.hpp"
#include "self_test.hpp"

namespace cm = felis::hal::cortexm;

namespace {

constexpr int kStatusPass = 0;
constexpr int kStatusSelfTestFailed = 1;
constexpr int kStatusBadTable = 2;

// Static: the parsed table header lives in .bss, not on the stack.
felis::fw::QTable g_table;

}  // namespace

int main() {
  cm::SysTickTimeBase::Start(1000u);
  cm::ConsoleWrite("felis-fw-selftest ");
  cm::ConsoleWrite(cm::BoardName());
  const felis::fw::QTableError err =
      felis::fw::ParseQTable(cm::kDefaultPolicy, cm::kDefaultPolicyBytes, &g_table);
  if (err != felis::fw::QTableError::kOk) {
    cm::ConsoleWrite(": FAIL policy table refused, error ");
    cm::ConsoleWriteInt(static_cast<int>(err));
    cm::ConsoleWrite("\n");
    return kStatusBadTable;
  }
  const uint64_t t0_us = cm::SysTickTimeBase::NowUs();
  const cm::SelfTestResult r =
      cm::RunControllerSelfTest(cm::kDefaultPolicy, cm::kDefaultPolicyBytes);
  const uint64_t t1_us = cm::SysTickTimeBase::NowUs();

  cm::ConsoleWrite(r.failures == 0u ? ": PASS" : ": FAIL");
  cm::ConsoleWrite(" table ");
  cm::ConsoleWriteInt(g_table.num_states);
  cm::ConsoleWrite("x");
  cm::ConsoleWriteInt(g_table.num_actions);
  cm::ConsoleWrite(" (");
  cm::ConsoleWriteInt(static_cast<int64_t>(cm::kDefaultPolicyBytes));
  cm::ConsoleWrite(" B); self-test ");
  cm::ConsoleWriteInt(r.checks - r.failures);
  cm::ConsoleWrite("/");
  cm::ConsoleWriteInt(r.checks);
  cm::ConsoleWrite(" checks, ");
  cm::ConsoleWriteInt(r.ticks);
  cm::ConsoleWrite(" ticks, release@");
  cm::ConsoleWriteInt(r.release_tick);
  cm::ConsoleWrite(" actions ");
  for (int i = 0; i < 3; ++i) {
    cm::ConsoleWriteInt(r.actions[i]);
    cm::ConsoleWrite(i < 2 ? "," : "");
  }
  cm::ConsoleWrite(" impact@");
  cm::ConsoleWriteInt(r.impact_tick);
  cm::ConsoleWrite(" fault@");
  cm::ConsoleWriteInt(r.fault_tick);
  cm::ConsoleWrite("; ");
  cm::ConsoleWriteInt(static_cast<int64_t>(t1_us - t0_us));
  cm::ConsoleWrite(" us; stack ");
  cm::ConsoleWriteInt(cm::StackHighWaterBytes());
  cm::ConsoleWrite("/");
  cm::ConsoleWriteInt(cm::StackReservedBytes());
  cm::ConsoleWrite(" B");
  if (r.first_failure != nullptr) {
    cm::ConsoleWrite("; first failure: ");
    cm::ConsoleWrite(r.first_failure);
  }
  cm::ConsoleWrite("\n");
  return r.failures == 0u ? kStatusPass : kStatusSelfTestFailed;
}
