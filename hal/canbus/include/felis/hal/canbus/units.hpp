// SPDX-License-Identifier: MIT
// Conversions between the firmware's types (binary angles, Q16 rad/s) and the MIT codec's
// micro-SI integers, plus the servo-command mapping. Integer-only, so the in-process loop
// (hal/sim via sim_host's bus model) applies exactly the quantization of the bus, and a
// lockstep run over CAN stays bit-for-bit equal to it.
#ifndef FELIS_HAL_CANBUS_UNITS_HPP_
#define FELIS_HAL_CANBUS_UNITS_HPP_

#include <cstdint>

#include "felis/can/messages.hpp"
#include "felis/can/mit.hpp"
#include "felis/fw/io.hpp"

namespace felis::hal::canbus {

// Binary angle (2^32 per turn, signed interpretation) <-> micro-radians, rounded to nearest.
int32_t AngleToUrad(fw::BinaryAngle angle);
fw::BinaryAngle UradToAngle(int32_t urad);  // wraps like any angle; |urad| clamped to 8e6
// Q16 rad/s <-> micro-rad/s, rounded to nearest (saturating).
int32_t Q16ToMicro(fw::Q16 v);
fw::Q16 MicroToQ16(int32_t micro);

// The firmware drives each servo with a velocity-like command (docs/design.md, "Servos"). On
// an MIT servo that is velocity mode: v_des = command, kp = 0, kd = kd_velocity
// (torque = kd (v_des - v)), t_ff = 0; p_des carries the target angle for the log only (kp = 0
// makes the servo ignore it). A disabled command (the safe output) is v_des = 0, same damping.
can::MitCommand ToMitCommand(const fw::ServoCommand& cmd, int32_t kd_velocity_unm_s_per_rad);
fw::ServoFeedback FromMitReply(const can::MitReply& reply, uint32_t timestamp_us);

// The controller's phase as telemetry and DONE frames carry it (the codec knows no firmware
// types); the two enums hold the same values, which the asserts keep so.
constexpr can::WirePhase ToWirePhase(fw::Phase phase) {
  static_assert(
      static_cast<uint8_t>(fw::Phase::kHeld) == static_cast<uint8_t>(can::WirePhase::kHeld) &&
          static_cast<uint8_t>(fw::Phase::kFalling) ==
              static_cast<uint8_t>(can::WirePhase::kFalling) &&
          static_cast<uint8_t>(fw::Phase::kLanded) ==
              static_cast<uint8_t>(can::WirePhase::kLanded) &&
          static_cast<uint8_t>(fw::Phase::kFault) == static_cast<uint8_t>(can::WirePhase::kFault),
      "fw::Phase and can::WirePhase must agree value for value");
  return static_cast<can::WirePhase>(static_cast<uint8_t>(phase) & 3U);
}

}  // namespace felis::hal::canbus

#endif  // FELIS_HAL_CANBUS_UNITS_HPP_
