// SPDX-License-Identifier: MIT
#include "felis/can/mit.hpp"

namespace felis::can {
namespace {

constexpr unsigned kPositionBits = 16;
constexpr unsigned kVelocityBits = 12;
constexpr unsigned kGainBits = 12;
constexpr unsigned kTorqueBits = 12;
constexpr uint8_t kCommandDlc = 8;
constexpr uint8_t kReplyDlc = 6;

uint8_t Byte(uint32_t v) {
  return static_cast<uint8_t>(v & 0xFFU);
}

bool IsSpecialPrefix(const Frame& f) {
  for (int i = 0; i < 7; ++i) {
    if (f.data[i] != 0xFF) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool IsValid(const MotorConfig& c) {
  return c.node_id != kMitMasterId && IsValid(c.position_urad) && IsValid(c.velocity_urad_s) &&
         IsValid(c.kp_unm_per_rad) && IsValid(c.kd_unm_s_per_rad) && IsValid(c.torque_unm);
}

MotorConfig DefaultServoConfig(uint8_t node_id) {
  MotorConfig c;
  c.node_id = node_id;
  c.position_urad = {-4000000, 4000000};
  c.velocity_urad_s = {-16000000, 16000000};
  c.kp_unm_per_rad = {0, 10000000};
  c.kd_unm_s_per_rad = {0, 500000};
  c.torque_unm = {-500000, 500000};
  return c;
}

Frame EncodeMitCommand(const MotorConfig& c, const MitCommand& cmd, bool* saturated) {
  const uint32_t p = Quantize(cmd.position_urad, c.position_urad, kPositionBits, saturated);
  const uint32_t v = Quantize(cmd.velocity_urad_s, c.velocity_urad_s, kVelocityBits, saturated);
  const uint32_t kp = Quantize(cmd.kp_unm_per_rad, c.kp_unm_per_rad, kGainBits, saturated);
  const uint32_t kd = Quantize(cmd.kd_unm_s_per_rad, c.kd_unm_s_per_rad, kGainBits, saturated);
  const uint32_t t = Quantize(cmd.torque_unm, c.torque_unm, kTorqueBits, saturated);
  Frame f;
  f.id = c.node_id;
  f.dlc = kCommandDlc;
  f.data[0] = Byte(p >> 8);
  f.data[1] = Byte(p);
  f.data[2] = Byte(v >> 4);
  f.data[3] = Byte(((v & 0xFU) << 4) | (kp >> 8));
  f.data[4] = Byte(kp);
  f.data[5] = Byte(kd >> 4);
  f.data[6] = Byte(((kd & 0xFU) << 4) | (t >> 8));
  f.data[7] = Byte(t);
  return f;
}

Frame EncodeMitSpecial(const MotorConfig& c, MitSpecial special) {
  Frame f;
  f.id = c.node_id;
  f.dlc = kCommandDlc;
  for (int i = 0; i < 7; ++i) {
    f.data[i] = 0xFF;
  }
  switch (special) {
    case MitSpecial::kEnterMotorMode:
      f.data[7] = 0xFC;
      break;
    case MitSpecial::kExitMotorMode:
      f.data[7] = 0xFD;
      break;
    case MitSpecial::kSetZero:
      f.data[7] = 0xFE;
      break;
    case MitSpecial::kNone:
      f.data[7] = 0xFD;
      break;  // no "none" frame exists: exit is safest
  }
  return f;
}

Frame EncodeMitReply(const MotorConfig& c, const MitReply& r, bool* saturated) {
  const uint32_t p = Quantize(r.position_urad, c.position_urad, kPositionBits, saturated);
  const uint32_t v = Quantize(r.velocity_urad_s, c.velocity_urad_s, kVelocityBits, saturated);
  const uint32_t t = Quantize(r.torque_unm, c.torque_unm, kTorqueBits, saturated);
  Frame f;
  f.id = kMitMasterId;
  f.dlc = kReplyDlc;
  f.data[0] = c.node_id;
  f.data[1] = Byte(p >> 8);
  f.data[2] = Byte(p);
  f.data[3] = Byte(v >> 4);
  f.data[4] = Byte(((v & 0xFU) << 4) | (t >> 8));
  f.data[5] = Byte(t);
  return f;
}

Status DecodeMitCommand(const MotorConfig& c, const Frame& f, MitCommand* cmd,
                        MitSpecial* special) {
  if (f.id != c.node_id) {
    return Status::kUnknownId;
  }
  if (f.dlc != kCommandDlc) {
    return Status::kWrongDlc;
  }
  MitSpecial s = MitSpecial::kNone;
  if (IsSpecialPrefix(f)) {
    if (f.data[7] == 0xFC) {
      s = MitSpecial::kEnterMotorMode;
    }
    if (f.data[7] == 0xFD) {
      s = MitSpecial::kExitMotorMode;
    }
    if (f.data[7] == 0xFE) {
      s = MitSpecial::kSetZero;
    }
  }
  if (special != nullptr) {
    *special = s;
  }
  if (s != MitSpecial::kNone || cmd == nullptr) {
    return Status::kOk;
  }
  const uint32_t p = (uint32_t{f.data[0]} << 8) | f.data[1];
  const uint32_t v = (uint32_t{f.data[2]} << 4) | (uint32_t{f.data[3]} >> 4);
  const uint32_t kp = ((uint32_t{f.data[3]} & 0xFU) << 8) | f.data[4];
  const uint32_t kd = (uint32_t{f.data[5]} << 4) | (uint32_t{f.data[6]} >> 4);
  const uint32_t t = ((uint32_t{f.data[6]} & 0xFU) << 8) | f.data[7];
  cmd->position_urad = Dequantize(p, c.position_urad, kPositionBits);
  cmd->velocity_urad_s = Dequantize(v, c.velocity_urad_s, kVelocityBits);
  cmd->kp_unm_per_rad = Dequantize(kp, c.kp_unm_per_rad, kGainBits);
  cmd->kd_unm_s_per_rad = Dequantize(kd, c.kd_unm_s_per_rad, kGainBits);
  cmd->torque_unm = Dequantize(t, c.torque_unm, kTorqueBits);
  return Status::kOk;
}

Status DecodeMitReply(const MotorConfig* motors, uint32_t count, const Frame& f, MitReply* r,
                      uint32_t* motor_index) {
  if (f.id != kMitMasterId) {
    return Status::kUnknownId;
  }
  if (f.dlc != kReplyDlc) {
    return Status::kWrongDlc;
  }
  for (uint32_t i = 0; motors != nullptr && i < count; ++i) {
    const MotorConfig& c = motors[i];
    if (c.node_id != f.data[0]) {
      continue;
    }
    if (motor_index != nullptr) {
      *motor_index = i;
    }
    if (r == nullptr) {
      return Status::kOk;
    }
    r->node_id = f.data[0];
    const uint32_t p = (uint32_t{f.data[1]} << 8) | f.data[2];
    const uint32_t v = (uint32_t{f.data[3]} << 4) | (uint32_t{f.data[4]} >> 4);
    const uint32_t t = ((uint32_t{f.data[4]} & 0xFU) << 8) | f.data[5];
    r->position_urad = Dequantize(p, c.position_urad, kPositionBits);
    r->velocity_urad_s = Dequantize(v, c.velocity_urad_s, kVelocityBits);
    r->torque_unm = Dequantize(t, c.torque_unm, kTorqueBits);
    return Status::kOk;
  }
  return Status::kUnknownId;
}

}  // namespace felis::can
