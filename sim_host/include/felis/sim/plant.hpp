// SPDX-License-Identifier: MIT
// The Bullet plant: the robot of config/robot.json as one btMultiBody (front body = floating
// base, bracket on servo 1, rear body on servo 2), a flat ground, two servo models and the IMU.
//
// Calling pattern (one drop): construct, then repeatedly SetServoCommand() at the servo rate and
// StepImuPeriod() at the IMU rate until done(). The robot is held still for drop.hold_s (the IMU
// sees gravity, no physics runs), then released from rest; the episode lands at the first ground
// contact and runs drop.post_contact_s longer so the IMU sees the impact.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "felis/sim/imu_model.hpp"
#include "felis/sim/robot_model.hpp"
#include "felis/sim/servo_model.hpp"

namespace felis::sim {

// The stage of one drop in the plant (held still, falling, landed): the plant's own clock of
// the experiment, not the controller's estimate of it (fw::Phase).
enum class DropStage { kHeld, kFalling, kLanded };
const char* DropStageName(DropStage stage);

struct DropSetup {
  double psi0_deg = 180.0;
  double theta0_deg = 0.0;
  uint64_t seed = 1;  // IMU bias and noise
};

// The landing, taken at the first contact.
struct LandingReport {
  bool landed = false;   // touched the ground within drop.max_fall_s
  bool on_feet = false;  // first contact by a shin box and tilt below kOnFeetMaxTiltDeg
  double fall_time_s = 0;
  double psi_deg = 0, theta_deg = 0, tilt_deg = 0;  // front body posture, tilt of both bodies
  std::string first_contact_box;
  double angmom_drift_kg_m2_s = 0;      // max |L(t) - L(0)| over the flight, about the COM
  double peak_body_angmom_kg_m2_s = 0;  // peak |L| of the front body alone about the system COM
};

// A landing within this tilt whose first contact is a foot counts as "on its feet".
inline constexpr double kOnFeetMaxTiltDeg = 30.0;

// Everything observable about the plant at one instant (for traces and tests).
struct PlantState {
  double time_s;
  DropStage stage;
  Eigen::Quaterniond front_to_world, rear_to_world;  // geometric body frames
  Eigen::Vector3d front_omega_body_rad_s;            // front body rate, its own axes
  std::array<double, 2> joint_rad, joint_rad_s;
  Eigen::Vector3d angmom_kg_m2_s;        // total, about the system COM, world axes
  Eigen::Vector3d front_angmom_kg_m2_s;  // the front body's share of it
  Eigen::Vector3d com_m, com_velocity_m_s;
};

class Plant {
 public:
  Plant(const RobotParams& params, const DropSetup& setup);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Servo command (rad/s, velocity-like) for servo 0 (u1) or 1 (u2); takes effect at once.
  void SetServoCommand(int servo, double command_rad_s);
  // Advances one IMU period (1 / imu.rate_hz) and samples the IMU at its end.
  void StepImuPeriod();

  const ImuRaw& imu() const { return imu_raw_; }
  ServoFeedback servo_feedback(int servo) const;
  double servo_command(int servo) const { return servos_[servo].command_rad_s(); }
  PlantState state() const;
  DropStage stage() const { return stage_; }
  double time_s() const { return time_s_; }
  double release_time_s() const { return params_.drop.hold_s; }
  bool done() const { return done_; }
  const LandingReport& landing() const { return landing_; }
  const RobotModel& model() const { return model_; }
  const RobotParams& params() const { return params_; }
  // The specific force (m/s^2, front body axes) the IMU saw in its last sample, before noise.
  const Eigen::Vector3d& true_specific_force_m_s2() const { return specific_force_m_s2_; }
  // World pose of every box of model().boxes, in that order (for rendering the fall).
  struct BoxPose {
    Eigen::Vector3d centre_m;
    Eigen::Quaterniond orientation;  // box axes -> world
  };
  std::vector<BoxPose> BoxPoses() const;
  // Mass properties as Bullet holds them (for the model tests).
  double BulletTotalMassKg() const;
  Eigen::Vector3d BulletComWorldM() const;
  Eigen::Matrix3d BulletInertiaAboutComWorld() const;

 private:
  struct Bullet;
  // Construction, in order (plant.cpp).
  void BuildMultiBody();
  void PlaceAtDropHeight();
  void AddColliders();
  void AddMotorsAndLimits();
  void PhysicsStep();
  void DetectContact();
  Eigen::Vector3d ImuPointVelocityWorld() const;

  RobotParams params_;
  RobotModel model_;
  DropSetup setup_;
  std::unique_ptr<Bullet> bullet_;
  std::array<ServoModel, 2> servos_;
  ImuModel imu_model_;
  ImuRaw imu_raw_{};
  Eigen::Vector3d specific_force_m_s2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_imu_velocity_m_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d angmom0_ = Eigen::Vector3d::Zero();
  DropStage stage_ = DropStage::kHeld;
  double time_s_ = 0.0;
  double contact_time_s_ = 0.0;
  bool done_ = false;
  int substeps_per_imu_ = 1;
  LandingReport landing_;
  PlantState pre_step_state_{};
};

}  // namespace felis::sim
