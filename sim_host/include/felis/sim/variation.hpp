// SPDX-License-Identifier: MIT
// What varies between episodes beyond the paper: the drop orientation, sensor noise, and the
// robot's own figures (manufacturing spread), each drawn from a seed so runs reproduce.
#pragma once

#include <cstdint>

#include "felis/fw/state.hpp"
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

// The extended state (the paper's future work: the joint state makes it closer to Markov):
// psi 16 bins (wrapping), psi again in 8 bins over [-22.5, 22.5) deg (clamped: near upright,
// where the landing's roll error is decided, 5.625 deg bins instead of 22.5), the sign of theta
// (2 clamped bins split at 0: a drop's pitch stays near its start, docs/design.md), each joint
// angle 5 bins centred on the action levels. 6400 indices x 25 actions; 22 of the 128 psi bin
// pairs can occur (14 coarse bins, and the two at upright split in four), so 1100 of the states.
fw::StateSpace ExtendedStateSpace();

}  // namespace felis::sim
