// SPDX-License-Identifier: MIT
// Replays a joint trajectory recorded from the Bullet plant in the MuJoCo copy (free flight,
// RK4): the cross-engine check of the falling-cat effect. Only the joints are prescribed; the
// attitude of the bodies follows from the physics (conservation of angular momentum), so both
// engines must end with the same orientation if both integrate the same model correctly.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "felis/sim/mujoco/robot.hpp"

namespace felis::sim {

// One sample of the prescribed joint trajectory (e.g. every IMU period of the Bullet plant).
struct JointSample {
  double time_s;
  std::array<double, 2> joint_rad, joint_rad_s;
};

struct ReplayResult {
  double end_time_s = 0;                             // time of the last sample
  Eigen::Quaterniond front_to_world, rear_to_world;  // at end_time_s
  std::array<double, 2> joint_rad{};                 // at end_time_s
  double max_tracking_error_rad = 0;                 // max |q - q_ref| over the replay
  double angmom_drift_kg_m2_s = 0;                   // max |L(t) - L(0)| about the COM
  double peak_front_angmom_kg_m2_s = 0;              // peak |L| of the front body alone
  long steps = 0;
};

// Starts at rest at samples.front() (front attitude front_to_world, the sample's joint angles)
// and flies until samples.back().time_s, the joints tracking the samples (cubic Hermite
// interpolation of angle and rate between samples; the reference acceleration is taken at
// mid-step, as it is held over the step). Samples must be
// time-ordered, at least two. Throws std::invalid_argument otherwise.
ReplayResult MujocoReplay(const RobotParams& params, const Eigen::Quaterniond& front_to_world,
                          const std::vector<JointSample>& samples,
                          const MujocoOptions& options = {});
// The same on an existing MujocoRobot (reused across replays, e.g. in benchmarks).
ReplayResult MujocoReplay(MujocoRobot& robot, const Eigen::Quaterniond& front_to_world,
                          const std::vector<JointSample>& samples);

// The joint reference at time t_s (clamped to the sample range): angle, rate and acceleration
// of the cubic Hermite interpolant. *hint speeds up a monotone sweep (start it at 0).
struct JointReference {
  std::array<double, 2> joint_rad, joint_rad_s, joint_rad_s2;
};
JointReference InterpolateJoints(const std::vector<JointSample>& samples, double t_s, size_t* hint);

}  // namespace felis::sim
