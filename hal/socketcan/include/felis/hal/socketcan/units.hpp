// SPDX-License-Identifier: MIT
// Conversions between the firmware's types (binary angles, Q16 rad/s) and the MIT codec's
// micro-SI integers, plus the servo-command mapping. Integer-only, so the in-process loop
// (hal/sim) can apply exactly the same quantization as the bus and a lockstep HIL run stays
// bit-for-bit equal to it.
#pragma once

#include <cstdint>

#include "felis/can/mit.hpp"
#include "felis/fw/io.hpp"

namespace felis::hal::socketcan {

// Binary angle (2^32 per turn, signed interpretation) <-> micro-radians, rounded to nearest.
int32_t AngleToUrad(fw::BinaryAngle angle);
fw::BinaryAngle UradToAngle(int32_t urad);  // wraps like any angle; |urad| clamped to 8e6
// Q16 rad/s <-> micro-rad/s, rounded to nearest (saturating).
int32_t Q16ToMicro(fw::Q16 v);
fw::Q16 MicroToQ16(int32_t micro);

// The firmware drives each servo with a velocity-like command (DESIGN.md 2). On an MIT servo
// that is velocity mode: v_des = command, kp = 0, kd = kd_velocity (torque = kd (v_des - v)),
// t_ff = 0; p_des carries the target angle for the log only (kp = 0 makes the servo ignore
// it). A disabled command (the safe output) is v_des = 0 with the same damping.
can::MitCommand ToMitCommand(const fw::ServoCommand& cmd, int32_t kd_velocity_unm_s_per_rad);
fw::ServoFeedback FromMitReply(const can::MitReply& reply, uint32_t timestamp_us);

}  // namespace felis::hal::socketcan
