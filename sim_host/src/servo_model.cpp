// SPDX-License-Identifier: MIT
#include "felis/sim/servo_model.hpp"

#include <algorithm>
#include <cmath>

namespace felis::sim {

void ServoModel::Command(double command_rad_s, double now_s) {
  command_rad_s_ = command_rad_s;
  last_command_s_ = now_s;
  timed_out_ = false;
}

double ServoModel::Advance(double dt_s, double now_s) {
  if (now_s - last_command_s_ > params_.command_timeout_s) timed_out_ = true;
  const double wanted = timed_out_ ? 0.0
                                   : std::clamp(command_rad_s_, -params_.speed_limit_rad_s,
                                                params_.speed_limit_rad_s);
  // Exact discretisation of the first-order lag, stable for any dt.
  target_rad_s_ += (wanted - target_rad_s_) * (1.0 - std::exp(-dt_s / params_.time_constant_s));
  return target_rad_s_;
}

ServoFeedback ServoModel::Report(double angle_rad, double velocity_rad_s) const {
  const double angle_lsb = 2.0 * M_PI / std::ldexp(1.0, params_.encoder_bits);
  const double vel_lsb = 2.0 * kVelocityRangeRadS / 4095.0;
  const double v = std::clamp(velocity_rad_s, -kVelocityRangeRadS, kVelocityRangeRadS);
  return {std::round(angle_rad / angle_lsb) * angle_lsb, std::round(v / vel_lsb) * vel_lsb};
}

}  // namespace felis::sim
