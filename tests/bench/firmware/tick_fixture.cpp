// SPDX-License-Identifier: MIT
#include "tick_fixture.hpp"

#include <stdexcept>

namespace felis::bench {
namespace {

fw::ControllerConfig ConfigFor(TickKind kind) {
  fw::ControllerConfig c = fw::DefaultControllerConfig();
  c.max_fall_us = 0xFFFFFFFFu;
  if (kind == TickKind::kPolicy) {
    c.policy_period_ticks = 1;
    c.servo_period_ticks = 1;
  } else {
    c.policy_period_ticks = 0xFFFF;
    c.servo_period_ticks = 0xFFFF;
  }
  return c;
}

}  // namespace

const char* KindName(TickKind k) {
  return k == TickKind::kHeld ? "held" : (k == TickKind::kFalling ? "falling" : "policy");
}

TickFixture::TickFixture(TickKind kind, const std::vector<uint8_t>& table)
    : kind_(kind), table_(table), c_(ConfigFor(kind)) {
  if (c_.Start(table_.data(), table_.size()) != fw::QTableError::kOk) {
    throw std::runtime_error("bench: table refused");
  }
  in_.imu_fresh = true;
  in_.servo_fresh[0] = in_.servo_fresh[1] = true;
  // Held upside down, slightly tilted, with a small gyro bias and accel noise.
  in_.imu.gyro_raw[0] = 5;
  in_.imu.gyro_raw[1] = -3;
  in_.imu.gyro_raw[2] = 2;
  in_.imu.accel_raw[0] = 30;
  in_.imu.accel_raw[1] = -40;
  in_.imu.accel_raw[2] = -508;
  for (int i = 0; i < 400; ++i) c_.Step(Next());
  if (kind_ != TickKind::kHeld) {
    // Release, then a tumbling flight: 400 dps roll, small accel (flailing).
    in_.imu.accel_raw[0] = 25;
    in_.imu.accel_raw[1] = 12;
    in_.imu.accel_raw[2] = -30;
    in_.imu.gyro_raw[0] = 6560;
    in_.imu.gyro_raw[1] = -800;
    in_.imu.gyro_raw[2] = 300;
    for (int i = 0; i < 10; ++i) c_.Step(Next());
    if (c_.phase() != fw::Phase::kFalling) throw std::runtime_error("bench: no release");
  }
}

const fw::TickInputs& TickFixture::Next() {
  in_.now_us = t_us_;
  in_.imu.timestamp_us = t_us_;
  for (int s = 0; s < fw::kNumServos; ++s) {
    in_.servo[s].timestamp_us = t_us_;
    in_.servo[s].angle = in_.servo[s].angle + fw::BinaryAngle::FromRaw(1u << 22);  // moving
    in_.servo[s].velocity_rad_s = fw::Q16::FromRaw(3 << 16);
  }
  t_us_ += 1000;
  return in_;
}

}  // namespace felis::bench
