// SPDX-License-Identifier: MIT
// The closed loop in process: the firmware core (fw::Controller with the quantized table) flies
// the Bullet plant through hal/sim. Per 1 kHz tick the plant's raw IMU counts and servo reports
// go into the board, the controller steps, and its servo commands drive the plant's servos.
// Evaluation never takes a float shortcut: what flies is the firmware.
#pragma once

#include <functional>
#include <vector>

#include "felis/fw/controller.hpp"
#include "felis/sim/plant.hpp"
#include "felis/sim/policy_file.hpp"

namespace felis::sim {

struct PolicyDecision {
  double time_s;    // plant time of the decision
  uint32_t state;   // state index the firmware computed
  uint16_t action;  // action it chose
};

// What the bus did in a flight flown over it (FlyOverBus, bus_loop.hpp); over_bus false and
// the rest empty for the direct in-process loop.
struct BusFlightReport {
  bool over_bus = false;
  uint64_t frames_sent = 0, frames_lost = 0, frames_silenced = 0;  // device frames
  uint64_t safe_commands = 0;      // MIT commands the CAN board sent as the safe output
  double board_fault_s = -1.0;     // plant time of the board's first watchdog fault, or -1
  uint8_t board_fault_flags = 0;   // its can::kFault* bits then
  double controller_fault_s = -1;  // plant time the controller entered its fault phase, or -1
  uint16_t controller_flags = 0;   // fw::flags of the last tick
};

struct Flight {
  LandingReport landing;
  std::vector<PolicyDecision> decisions;
  fw::Phase final_phase = fw::Phase::kHeld;
  bool released = false;  // the firmware detected the release
  BusFlightReport bus;
};

// Called after every tick with the plant and the controller's outputs (traces, demo, tests).
using FlightObserver = std::function<void(const Plant&, const fw::TickOutputs&)>;

// Flies one drop with fw::DefaultControllerConfig() (the robot's generated constants). A
// selector (training only) replaces the table's argmax. Throws std::runtime_error if the
// controller refuses the table. With params.faults set, the flight is FlyOverBus's (the
// firmware behind the CAN board, the faults applied to the devices' frames); without, the
// board is hal/sim and every tick's samples arrive (the same landing bit for bit as over a
// fault-free bus).
Flight FlyClosedLoop(const RobotParams& params, const DropSetup& setup, const Policy& policy,
                     const FlightObserver& observer = {}, fw::ActionSelector* selector = nullptr);

}  // namespace felis::sim
