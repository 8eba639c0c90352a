// SPDX-License-Identifier: MIT
// A hobby micro servo as the plant sees it (MG90S class, config/robot.json "servo"): it takes a
// velocity-like command (the paper's "voltage", rad/s), follows it with a first-order lag of
// time_constant_s, saturated at speed_limit_rad_s; the torque limit is enforced by the joint
// motor that realises the velocity (Bullet / MuJoCo). It zeroes its command when none arrived
// within command_timeout_s, and reports angle and velocity quantized as a real encoder would.
#pragma once

#include "felis/sim/robot_params.hpp"

namespace felis::sim {

struct ServoFeedback {
  double angle_rad;
  double velocity_rad_s;
};

class ServoModel {
 public:
  explicit ServoModel(const ServoParams& params) : params_(params) {}

  // A new command at time now_s (any rate).
  void Command(double command_rad_s, double now_s);
  // Advances the lag by dt_s; returns the velocity the motor drives towards (rad/s).
  double Advance(double dt_s, double now_s);
  // What the servo reports for a true joint state.
  ServoFeedback Report(double angle_rad, double velocity_rad_s) const;

  double command_rad_s() const { return command_rad_s_; }
  double velocity_target_rad_s() const { return target_rad_s_; }
  bool timed_out() const { return timed_out_; }

  // Feedback velocity range and resolution (12 bit over +-kVelocityRange, as MIT-protocol
  // motor controllers report it).
  static constexpr double kVelocityRangeRadS = 30.0;

 private:
  ServoParams params_;
  double command_rad_s_ = 0.0;
  double last_command_s_ = 0.0;
  double target_rad_s_ = 0.0;
  bool timed_out_ = false;
};

}  // namespace felis::sim
