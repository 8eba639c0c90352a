// SPDX-License-Identifier: MIT
// One drop flown open loop: a list of action indices, one per policy period, turned into servo
// commands by a plain host PD (the paper's law; the firmware core has the real, fixed-point one).
// This is the plant's own driver for `felis drop --actions` and the physics tests.
#pragma once

#include <functional>
#include <vector>

#include "felis/sim/plant.hpp"

namespace felis::sim {

// Action a in [0, levels^2): servo 1 takes level a / levels, servo 2 level a % levels.
struct ActionTargets {
  double servo1_rad, servo2_rad;
};
ActionTargets TargetsForAction(const ControllerParams& controller, int action);
int NeutralAction(const ControllerParams& controller);

// Called after every IMU period with the plant (for traces and tests).
using PlantObserver = std::function<void(const Plant&)>;

// Flies one drop. An empty action list holds the neutral targets (the "unlearned" robot); the
// last action is held after the list ends. Throws std::invalid_argument on a bad action index.
LandingReport RunOpenLoopDrop(const RobotParams& params, const DropSetup& setup,
                              const std::vector<int>& actions, const PlantObserver& observer = {});

}  // namespace felis::sim
