// SPDX-License-Identifier: MIT
#include "felis/can/decoder.hpp"

namespace felis::can {

Decoder::Decoder(const MotorConfig* motors, uint32_t count) {
  for (uint32_t i = 0; motors != nullptr && i < count && i < kMaxMotors; ++i) {
    motors_[i] = motors[i];
    motor_count_ = i + 1;
  }
}

Status Decoder::Decode(const Frame& frame, Message* out) {
  Message scratch;
  Message* m = out != nullptr ? out : &scratch;
  m->kind = Kind::kNone;
  const Status s = DecodeUncounted(frame, m);
  if (s != Status::kOk) {
    m->kind = Kind::kNone;
  }
  return counters_.Count(s);
}

Status Decoder::DecodeUncounted(const Frame& f, Message* m) {
  // ID first, then DLC, as every decoder does: a frame on an ID outside the plan is unknown
  // whatever its length; on a known ID any DLC but the defined one (including > 8) is wrong.
  if (f.id > kMaxStandardId) {
    return Status::kUnknownId;
  }
  if (f.id == kMitMasterId) {
    const Status s = DecodeMitReply(motors_, motor_count_, f, &m->mit_reply, &m->motor_index);
    if (s == Status::kOk) {
      m->kind = Kind::kMitReply;
    }
    return s;
  }
  for (uint32_t i = 0; i < motor_count_; ++i) {
    if (f.id != motors_[i].node_id) {
      continue;
    }
    const Status s = DecodeMitCommand(motors_[i], f, &m->mit_command, &m->mit_special);
    if (s == Status::kOk) {
      m->kind = m->mit_special == MitSpecial::kNone ? Kind::kMitCommand : Kind::kMitSpecial;
      m->motor_index = i;
    }
    return s;
  }
  Status s = Status::kUnknownId;
  Kind k = Kind::kNone;
  switch (f.id) {
    case kImuGyroId:
      s = DecodeImuGyro(f, &m->imu);
      k = Kind::kImuGyro;
      break;
    case kImuAccelId:
      s = DecodeImuAccel(f, &m->imu);
      k = Kind::kImuAccel;
      break;
    case kTelemetryStatusId:
      s = can::Decode(f, &m->status);
      k = Kind::kTelemetryStatus;
      break;
    case kTelemetryAttitudeId:
      s = can::Decode(f, &m->attitude);
      k = Kind::kTelemetryAttitude;
      break;
    case kTelemetryServoId:
      s = can::Decode(f, &m->servo);
      k = Kind::kTelemetryServo;
      break;
    case kTelemetryBusId:
      s = can::Decode(f, &m->bus);
      k = Kind::kTelemetryBus;
      break;
    case kLockstepSyncId:
      s = can::Decode(f, &m->sync);
      k = Kind::kLockstepSync;
      break;
    case kLockstepDoneId:
      s = can::Decode(f, &m->done);
      k = Kind::kLockstepDone;
      break;
    case kLockstepControlId:
      s = can::Decode(f, &m->control);
      k = Kind::kLockstepControl;
      break;
    default:
      break;
  }
  if (s == Status::kOk) {
    m->kind = k;
  }
  return s;
}

}  // namespace felis::can
