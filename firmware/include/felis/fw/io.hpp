// SPDX-License-Identifier: MIT
// The plain data the controller exchanges with the outside world, per 1 kHz tick. These are
// the types the HAL interfaces (hal/include/felis/hal/) carry; they hold no pointers and
// have fixed sizes, so backends can copy them, put them in CAN frames or golden files.
#ifndef FELIS_FW_IO_HPP_
#define FELIS_FW_IO_HPP_

#include <cstdint>

#include "felis/fw/angle.hpp"
#include "felis/fw/fixed.hpp"

namespace felis::fw {

inline constexpr int kNumServos = 2;  // servo 1: front body about y; servo 2: rear about z

// One IMU sample in the IMU's own axes (= front body axes), raw counts as the sensor
// reports them: gyro at kGyroLsbPerDps, accel at kAccelLsbPerG (robot_constants.hpp).
struct ImuSample {
  int16_t gyro_raw[3] = {0, 0, 0};
  int16_t accel_raw[3] = {0, 0, 0};
  uint32_t timestamp_us = 0;  // sensor sample time on the controller's clock
};

// One servo's report: shaft angle (binary angle, full turn = 2^32) and velocity in rad/s.
struct ServoFeedback {
  BinaryAngle angle;
  Q16 velocity_rad_s;
  uint32_t timestamp_us = 0;
};

// What the controller asks of one servo: the velocity-like command (the paper's "voltage",
// rad/s, already limited to the servo's speed limit) and the target angle behind it.
struct ServoCommand {
  Q16 velocity_rad_s;
  BinaryAngle target;
  bool enabled = false;  // false: the safe output (velocity 0, servo free to stop)
};

enum class Phase : uint8_t { kHeld = 0, kFalling = 1, kLanded = 2, kFault = 3 };

// Fault and warning bits in Telemetry::flags.
namespace flags {
inline constexpr uint16_t kImuStale = 1u << 0;         // fault: no IMU sample within timeout
inline constexpr uint16_t kServoStale = 1u << 1;       // fault: no servo feedback within timeout
inline constexpr uint16_t kBadTable = 1u << 2;         // fault: Q-table refused at start
inline constexpr uint16_t kGyroSaturated = 1u << 8;    // warning: a gyro axis at full scale
inline constexpr uint16_t kAccelSaturated = 1u << 9;   // warning: an accel axis at full scale
inline constexpr uint16_t kAccelGated = 1u << 10;      // info: accel correction off this tick
inline constexpr uint16_t kBiasCalibrated = 1u << 11;  // info: a gyro bias estimate exists
inline constexpr uint16_t kFaultMask = 0x00FF;
}  // namespace flags

// Per-tick telemetry: what a person debugging a fall needs.
struct Telemetry {
  uint32_t tick = 0;     // ticks since start
  uint32_t time_us = 0;  // the controller clock at this tick
  Phase phase = Phase::kHeld;
  uint8_t action = 0;        // last policy action index (servo-1 level * levels + servo-2)
  uint16_t flags = 0;        // flags::*
  uint32_t state_index = 0;  // last quantized state index
  BinaryAngle psi;           // estimated roll of the front body (pinned convention)
  BinaryAngle theta;         // estimated pitch of the long axis
  Q30 quat[4];               // estimated attitude (w, x, y, z), body -> world
};

// Everything one tick consumes. A backend fills it from its sensors; *_fresh says the
// sample arrived since the previous tick (stale data is detected from timestamps).
struct TickInputs {
  uint32_t now_us = 0;
  bool imu_fresh = false;
  ImuSample imu;
  bool servo_fresh[kNumServos] = {false, false};
  ServoFeedback servo[kNumServos];
};

// Everything one tick produces. servo_update: the commands were recomputed this tick (a
// backend may send them only then; sending them every tick is also correct).
struct TickOutputs {
  bool servo_update = false;
  ServoCommand cmd[kNumServos];
  Telemetry telemetry;
};

}  // namespace felis::fw

#endif  // FELIS_FW_IO_HPP_
