// SPDX-License-Identifier: MIT
#include "felis/sim/bus_model.hpp"

#include <cmath>

#include "felis/hal/canbus/units.hpp"

namespace felis::sim {
namespace {

int32_t Micro(double v) {
  const double m = std::nearbyint(v * 1e6);
  if (!(m > -2147483648.0)) {
    return INT32_MIN;  // also NaN: the servo reports the range end
  }
  if (m > 2147483647.0) {
    return INT32_MAX;
  }
  return static_cast<int32_t>(m);
}

}  // namespace

can::MitReply ReplyFromPlant(const can::MotorConfig& motor, double angle_rad, double velocity_rad_s,
                             double torque_n_m) {
  return can::MitReply{motor.node_id, Micro(angle_rad), Micro(velocity_rad_s), Micro(torque_n_m)};
}

fw::ServoFeedback FeedbackViaBus(const can::MotorConfig& motor, double angle_rad,
                                 double velocity_rad_s, double torque_n_m, uint32_t stamp_us) {
  const can::Frame f = can::EncodeMitReply(
      motor, ReplyFromPlant(motor, angle_rad, velocity_rad_s, torque_n_m), nullptr);
  can::MitReply r;
  can::DecodeMitReply(&motor, 1, f, &r, nullptr);
  return hal::canbus::FromMitReply(r, stamp_us);
}

double VelocityFromCommand(const can::MitCommand& decoded) {
  return static_cast<double>(decoded.velocity_urad_s) * 1e-6;
}

double CommandViaBus(const can::MotorConfig& motor, const fw::ServoCommand& cmd,
                     int32_t kd_velocity_unm_s_per_rad) {
  const can::Frame f = can::EncodeMitCommand(
      motor, hal::canbus::ToMitCommand(cmd, kd_velocity_unm_s_per_rad), nullptr);
  can::MitCommand d;
  can::DecodeMitCommand(motor, f, &d, nullptr);
  return VelocityFromCommand(d);
}

}  // namespace felis::sim
