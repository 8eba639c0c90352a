// SPDX-License-Identifier: MIT
// The MuJoCo copy of the robot: an independent physics engine (MuJoCo 2.2.2, RK4) flying the
// same model as the Bullet plant, built from the same RobotModel (config/robot.json), for
// cross-engine tests and benchmarks. Free flight only: no ground, no contacts.
//
// Model: body "front" on a free joint, "bracket" on hinge "servo1", "rear" on hinge "servo2",
// body frames = the RobotModel's geometric link frames, one box geom per BoxPart with its mass
// (MuJoCo computes each body's inertia from its geoms). The hinges follow a prescribed joint
// trajectory by computed torque: each step, the hinge torques (internal, equal and opposite on
// the two bodies, so they conserve total angular momentum) that give the joints the reference
// acceleration plus a PD correction, with the floating base free. The torques are held over the
// RK4 step, so RK4 integrates smooth rigid-body dynamics, not a stiff servo loop.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>

#include "felis/sim/robot_model.hpp"
#include "felis/sim/robot_params.hpp"

struct mjModel_;
struct mjData_;

namespace felis::sim {

struct MujocoOptions {
  double timestep_s = 0.0;  // 0 = drop.physics_dt_s of the parameters
  // Joint tracking error dynamics: a critically damped pair of poles at -tracking_rad_s (the PD
  // correction on top of the reference acceleration), applied once per step, so it needs
  // tracking_rad_s * timestep_s well below 1 (the constructor rejects more than 0.5).
  double tracking_rad_s = 400.0;
};

// MJCF text of the robot (gravity from drop.gravity_m_s2, RK4, the timestep).
std::string RobotMjcf(const RobotParams& params, const RobotModel& model, double timestep_s);

class MujocoRobot {
 public:
  // Throws std::runtime_error with MuJoCo's message if the model does not compile, and
  // std::invalid_argument for options out of range.
  MujocoRobot(const RobotParams& params, const MujocoOptions& options = {});
  ~MujocoRobot();
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  // Places the robot at rest: front geometric frame origin and attitude (world), joint angles.
  void SetRestPose(const Eigen::Vector3d& front_origin_m, const Eigen::Quaterniond& front_to_world,
                   const std::array<double, 2>& joint_rad);
  // One RK4 step of timestep_s() with the joints tracking a reference given at the step's start
  // (angle rad, rate rad/s) and its acceleration (rad/s^2) over the step.
  void StepTracking(const std::array<double, 2>& joint_rad,
                    const std::array<double, 2>& joint_rad_s,
                    const std::array<double, 2>& joint_rad_s2);
  void Step();  // one RK4 step of timestep_s(), hinges free (no torque)

  double time_s() const;
  double timestep_s() const;
  Eigen::Quaterniond front_to_world() const;  // geometric body frames
  Eigen::Quaterniond rear_to_world() const;
  Eigen::Vector3d front_origin_m() const;
  std::array<double, 2> joint_rad() const;
  // Total angular momentum about the system COM and the front body's share of it (world axes).
  Eigen::Vector3d AngularMomentum() const;
  Eigen::Vector3d FrontAngularMomentum() const;
  // Mass properties as MuJoCo compiled them (valid after SetRestPose or Step).
  double TotalMassKg() const;
  Eigen::Vector3d ComWorldM() const;
  Eigen::Matrix3d InertiaAboutComWorld() const;
  // Lowest point of all box geoms (world z, m).
  double LowestPointZM() const;

  const mjModel_* model() const { return m_; }
  const mjData_* data() const { return d_; }

 private:
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  void Refresh();  // derived quantities after an RK4 step
  double kp_per_s2_ = 0, kv_per_s_ = 0;
  std::array<int, 2> hinge_qpos_{}, hinge_dof_{};
};

}  // namespace felis::sim
