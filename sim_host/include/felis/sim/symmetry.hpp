// SPDX-License-Identifier: MIT
// The robot's left-right mirror (body y -> -y) as a map on the firmware's state and action
// indices, so Sarsa can learn from each episode's mirror image as well (data augmentation by a
// symmetry of the dynamics).
//
// Under the mirror, roll psi, the rear servo's angle (about the rear body's z, an axis in the
// mirror plane) and the roll and yaw rates change sign; pitch theta, the front servo's angle
// (about the front body's y, normal to the plane), the pitch rate and the decision count do
// not. The body is symmetric but for the 3 mm lateral offset of servo 2
// (config/robot.json waist.servo2_from_servo1_y_m): mirrored open-loop drops land within about
// 2 deg of the mirror of the original's landing.
#pragma once

#include <cstdint>
#include <vector>

#include "felis/fw/state.hpp"
#include "felis/sim/sarsa.hpp"

namespace felis::sim {

class Mirror {
 public:
  // Throws std::invalid_argument if a sign-changing dimension's bins are not symmetric about
  // zero, or the servo-2 levels are not (levels_deg: the controller's action levels).
  Mirror(const fw::StateSpace& space, const std::vector<double>& levels_deg);

  uint32_t State(uint32_t index) const;
  uint16_t Action(uint16_t action) const;
  // The mirror image of an episode's decisions.
  std::vector<Step> Episode(const std::vector<Step>& steps) const;

 private:
  fw::StateSpace space_;
  int num_levels_;
};

// Whether the mirror changes the sign of this feature.
bool MirrorNegates(fw::Feature f);

}  // namespace felis::sim
