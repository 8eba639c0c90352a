// SPDX-License-Identifier: MIT
// MIT Mini Cheetah motor protocol (Ben Katz, "A low cost modular actuator for dynamic robots",
// MIT 2018; bgkatz/motorcontrol firmware; also CubeMars "MIT mode"), integer-only.
//
// Command (to the servo's node ID, DLC 8), big-endian bit fields:
//   B0 = p[15:8]  B1 = p[7:0]  B2 = v[11:4]  B3 = v[3:0]<<4 | kp[11:8]  B4 = kp[7:0]
//   B5 = kd[11:4] B6 = kd[3:0]<<4 | t[11:8]  B7 = t[7:0]
// Reply (on the master ID, DLC 6): B0 = node id, B1..B2 = p[15:0], B3 = v[11:4],
//   B4 = v[3:0]<<4 | t[11:8], B5 = t[7:0].
// Special frames (node ID, DLC 8): FF FF FF FF FF FF FF FC enter motor mode, ...FD exit motor
// mode, ...FE set the current position as zero.
// The servo applies torque = kp (p_des - p) + kd (v_des - v) + t_ff and zeroes its command when
// no frame arrives within its timeout. Every field is scaled linearly over a per-motor range
// (MotorConfig) with scaling.hpp; values are micro-SI integers.
#pragma once

#include <cstdint>

#include "felis/can/frame.hpp"
#include "felis/can/ids.hpp"
#include "felis/can/scaling.hpp"

namespace felis::can {

// Per-motor configuration: node ID and the wire ranges of each field (both ends must match
// the servo's own configuration, or positions decode wrongly).
struct MotorConfig {
  uint8_t node_id = 0;
  Range position_urad;
  Range velocity_urad_s;
  Range kp_unm_per_rad;    // micro N m per rad
  Range kd_unm_s_per_rad;  // micro N m s per rad
  Range torque_unm;        // micro N m (feed-forward in commands, measured in replies)
};

// True if node_id is not the master ID and every range has
// min < max. Encoders/decoders stay defined on an invalid config but produce meaningless values.
bool IsValid(const MotorConfig& config);

// Defaults for felis' waist servos (a 9 g MG90S-class micro servo, config/robot.json: 10.47
// rad/s, 0.22 N m, joint limit 100 deg): position +-4 rad (covers +-100 deg and a full turn of
// margin, 122 urad/LSB), velocity +-16 rad/s (7.8 mrad/s/LSB), kp 0..10 N m/rad, kd
// 0..0.5 N m s/rad, torque +-0.5 N m (0.24 mN m/LSB).
MotorConfig DefaultServoConfig(uint8_t node_id);

struct MitCommand {
  int32_t position_urad = 0;
  int32_t velocity_urad_s = 0;
  int32_t kp_unm_per_rad = 0;
  int32_t kd_unm_s_per_rad = 0;
  int32_t torque_unm = 0;
};

struct MitReply {
  uint8_t node_id = 0;
  int32_t position_urad = 0;
  int32_t velocity_urad_s = 0;
  int32_t torque_unm = 0;
};

enum class MitSpecial : uint8_t { kNone = 0, kEnterMotorMode, kExitMotorMode, kSetZero };

// Encoders. *saturated (optional) is set when a value lay outside its range and was clamped
// (the frame is still valid: the servo receives the range end).
Frame EncodeMitCommand(const MotorConfig& config, const MitCommand& command, bool* saturated);
Frame EncodeMitSpecial(const MotorConfig& config, MitSpecial special);
Frame EncodeMitReply(const MotorConfig& config, const MitReply& reply, bool* saturated);

// Servo side: decodes a frame addressed to `config.node_id` into either a command (*special =
// kNone) or a special frame. kUnknownId if the ID is not the node ID, kWrongDlc unless DLC 8.
Status DecodeMitCommand(const MotorConfig& config, const Frame& frame, MitCommand* command,
                        MitSpecial* special);

// Controller side: decodes a reply on kMitMasterId from one of `count` motors; *motor_index
// receives which. kUnknownId for another ID or a node byte no motor has; kWrongDlc unless 6.
Status DecodeMitReply(const MotorConfig* motors, uint32_t count, const Frame& frame,
                      MitReply* reply, uint32_t* motor_index);

}  // namespace felis::can
