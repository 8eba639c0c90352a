// SPDX-License-Identifier: MIT
// What the CAN bus does to the numbers, for the plant side (host, double precision).
// The plant as a CAN peer builds its MIT replies with ReplyFromPlant() and reads commands
// with VelocityFromCommand(); the in-process loop (hal/sim) gets bit-for-bit the same
// firmware inputs and plant inputs by calling FeedbackViaBus() / CommandViaBus(), which run
// exactly the encode -> frame -> decode path the portable CAN board (hal/canbus) runs. That
// is what makes a lockstep run over CAN equal to the in-process closed loop.
#pragma once

#include <cstdint>

#include "felis/can/messages.hpp"
#include "felis/can/mit.hpp"
#include "felis/fw/io.hpp"

namespace felis::sim {

// Plant servo state -> the MIT reply the servo sends (values rounded to micro units).
can::MitReply ReplyFromPlant(const can::MotorConfig& motor, double angle_rad, double velocity_rad_s,
                             double torque_n_m);

// The ServoFeedback the firmware receives over the bus for that state, stamped stamp_us.
fw::ServoFeedback FeedbackViaBus(const can::MotorConfig& motor, double angle_rad,
                                 double velocity_rad_s, double torque_n_m, uint32_t stamp_us);

// The velocity command (rad/s) the servo decodes from a received MIT command frame.
double VelocityFromCommand(const can::MitCommand& decoded);

// The velocity command (rad/s) the plant's servo sees when the firmware sends `cmd` over the
// bus: ToMitCommand -> EncodeMitCommand -> DecodeMitCommand -> VelocityFromCommand.
double CommandViaBus(const can::MotorConfig& motor, const fw::ServoCommand& cmd,
                     int32_t kd_velocity_unm_s_per_rad);

// An IMU count as an IMU frame can carry it: -32768 is the frame's "invalid" marker
// (can::kImuInvalidRaw, rejected by the decoder), so a real sensor clips at -32767. The plant's
// saturated samples (an impact) must be clipped the same way in both loops.
constexpr int16_t ImuRawViaBus(int16_t raw) {
  return raw == can::kImuInvalidRaw ? -32767 : raw;
}

}  // namespace felis::sim
