// SPDX-License-Identifier: MIT
// What varies between episodes beyond the paper: the drop orientation, sensor noise, and the
// robot's own figures (manufacturing spread), each drawn from a seed so runs reproduce.
#pragma once

#include <cstdint>

#include "felis/sim/posture.hpp"
#include "felis/sim/robot_params.hpp"

namespace felis::sim {

// Any roll, pitch within +-max_pitch_deg (a larger pitch cannot be corrected by this body with
// zero angular momentum: docs/design.md, "What the physics allows").
PostureDeg RandomOrientation(uint64_t seed, double max_pitch_deg = 15.0);

// The robot randomization of extended-mode training and rollouts (felis train, felis improve), %.
inline constexpr double kExtendedRandomizePct = 10.0;

// Scales the masses, servo torque, speed and lag by independent factors in 1 +- pct/100.
RobotParams RandomizeParams(RobotParams p, double pct, uint64_t seed);

// No IMU noise or bias.
RobotParams WithoutSensorNoise(RobotParams p);

}  // namespace felis::sim
