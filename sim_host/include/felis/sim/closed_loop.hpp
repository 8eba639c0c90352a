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

struct Flight {
  LandingReport landing;
  std::vector<PolicyDecision> decisions;
  fw::Phase final_phase = fw::Phase::kHeld;
  bool released = false;  // the firmware detected the release
};

// Called after every tick with the plant and the controller's outputs (traces, demo, tests).
using FlightObserver = std::function<void(const Plant&, const fw::TickOutputs&)>;

// Flies one drop with fw::DefaultControllerConfig() (the robot's generated constants). A
// selector (training only) replaces the table's argmax. Throws std::runtime_error if the
// controller refuses the table.
Flight FlyClosedLoop(const RobotParams& params, const DropSetup& setup, const Policy& policy,
                     const FlightObserver& observer = {}, fw::ActionSelector* selector = nullptr);

}  // namespace felis::sim
