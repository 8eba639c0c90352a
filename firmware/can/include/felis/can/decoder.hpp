// SPDX-License-Identifier: MIT
// One entry point for every frame on a felis bus: identifies the frame by ID, decodes it with
// the matching decoder and counts the result. Used by the controller (servo replies, IMU,
// lockstep), the plant (servo commands, lockstep), loggers and the fuzz target. No heap: the
// motor table is copied into a fixed array.
#pragma once

#include <cstdint>

#include "felis/can/frame.hpp"
#include "felis/can/messages.hpp"
#include "felis/can/mit.hpp"

namespace felis::can {

enum class Kind : uint8_t {
  kNone = 0,
  kMitCommand,
  kMitSpecial,
  kMitReply,
  kImuGyro,
  kImuAccel,
  kTelemetryStatus,
  kTelemetryAttitude,
  kTelemetryServo,
  kTelemetryBus,
  kLockstepSync,
  kLockstepDone,
  kLockstepControl,
};

// Decoded frame; only the member named by `kind` is meaningful. motor_index is set for the
// three MIT kinds (index into the decoder's motor table).
struct Message {
  Kind kind = Kind::kNone;
  uint32_t motor_index = 0;
  MitCommand mit_command;
  MitSpecial mit_special = MitSpecial::kNone;
  MitReply mit_reply;
  ImuVector imu;
  TelemetryStatus status;
  TelemetryAttitude attitude;
  TelemetryServo servo;
  TelemetryBus bus;
  LockstepSync sync;
  LockstepDone done;
  LockstepControl control;
};

class Decoder {
 public:
  static constexpr uint32_t kMaxMotors = 4;

  // Copies up to kMaxMotors motor configs (extra ones are ignored; see motor_count()).
  Decoder(const MotorConfig* motors, uint32_t count);

  // Decodes `frame` into *out (out->kind = kNone on error) and counts the outcome.
  Status Decode(const Frame& frame, Message* out);

  const ErrorCounters& counters() const { return counters_; }
  uint32_t motor_count() const { return motor_count_; }
  const MotorConfig& motor(uint32_t i) const { return motors_[i < motor_count_ ? i : 0]; }

 private:
  Status DecodeUncounted(const Frame& frame, Message* out);

  MotorConfig motors_[kMaxMotors];
  uint32_t motor_count_ = 0;
  ErrorCounters counters_;
};

}  // namespace felis::can
