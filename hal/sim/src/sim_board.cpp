// SPDX-License-Identifier: MIT
#include "felis/hal/sim/sim_board.hpp"

#include <cmath>

namespace felis::hal::sim {

void SimBoard::PushImu(const fw::ImuSample& sample) {
  imu_ = sample;
  imu_fresh_ = true;
}

fw::BinaryAngle SimBoard::AngleFromRad(double angle_rad) {
  const double turns = angle_rad / (2.0 * M_PI);
  const double wrapped = turns - std::floor(turns);  // [0, 1)
  return fw::BinaryAngle::FromRaw(
      static_cast<uint32_t>(static_cast<uint64_t>(std::llround(wrapped * 4294967296.0))));
}

double SimBoard::RadFromAngle(fw::BinaryAngle angle) {
  return angle.Signed() * (2.0 * M_PI / 4294967296.0);
}

void SimBoard::PushServoFeedback(int index, double angle_rad, double velocity_rad_s,
                                 uint32_t stamp_us) {
  fw::ServoFeedback& fb = feedback_[index];
  fb.angle = AngleFromRad(angle_rad);
  fb.velocity_rad_s =
      fw::Q16::FromRaw(static_cast<int32_t>(std::llround(velocity_rad_s * 65536.0)));
  fb.timestamp_us = stamp_us;
  feedback_fresh_[index] = true;
}

bool SimBoard::TakeCommand(int index, fw::ServoCommand* out) {
  if (!command_fresh_[index]) return false;
  *out = command_[index];
  command_fresh_[index] = false;
  return true;
}

double SimBoard::CommandRadS(const fw::ServoCommand& cmd) {
  return cmd.enabled ? cmd.velocity_rad_s.raw() / 65536.0 : 0.0;
}

bool SimBoard::PollImuImpl(fw::ImuSample* out) {
  if (!imu_fresh_) return false;
  *out = imu_;
  imu_fresh_ = false;
  return true;
}

bool SimBoard::PollServoImpl(int index, fw::ServoFeedback* out) {
  if (!feedback_fresh_[index]) return false;
  *out = feedback_[index];
  feedback_fresh_[index] = false;
  return true;
}

void SimBoard::SendServoImpl(int index, const fw::ServoCommand& cmd) {
  command_[index] = cmd;
  command_fresh_[index] = true;
}

}  // namespace felis::hal::sim
