// SPDX-License-Identifier: MIT
// Power-on self-test of the controller, run by the firmware image before it would fly: the
// real fw::Controller behind the real hal::Runner, fed by a scripted board (a held robot at a
// known attitude, a release into free fall, a 90 deg/s roll, an impact, then a dead IMU) and
// checked against expectations derived from the scenario, not from the controller:
//   - a truncated table is refused (fault, safe outputs); the embedded one is accepted;
//   - held: no release, PD updates exactly every servo period, attitude from gravity within
//     1 deg of the scripted (psi, theta);
//   - release after exactly freefall_samples free-fall samples;
//   - each policy decision (at release and every policy period) picks the table's argmax for
//     the state of the scripted posture, and the servo commands go to that action's targets
//     at the speed limit (the scripted servos do not move, and every non-zero level is far
//     enough off for Kp to saturate);
//   - gyro integration: the roll rate moves psi by 9 deg within 1 deg;
//   - impact at the scripted tick, then the IMU timeout faults with the safe output.
#pragma once

#include <cstddef>
#include <cstdint>

namespace felis::hal::cortexm {

struct SelfTestResult {
  uint32_t checks = 0;
  uint32_t failures = 0;
  const char* first_failure = nullptr;  // description of the first failed check
  uint32_t ticks = 0;                   // controller ticks run
  uint32_t release_tick = 0;
  uint32_t impact_tick = 0;
  uint32_t fault_tick = 0;
  uint16_t actions[3] = {0, 0, 0};  // the three policy decisions
};

// Runs the scenario against a controller started on `table` (size bytes, caller-owned).
// Uses statically allocated state only; not reentrant.
SelfTestResult RunControllerSelfTest(const uint8_t* table, size_t size);

}  // namespace felis::hal::cortexm
