// SPDX-License-Identifier: MIT
#include "felis/can/messages.hpp"

#include <cstddef>

namespace felis::can {
namespace {

Frame Make(uint32_t id, uint8_t dlc) {
  Frame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

// ID first, then DLC: a frame on another ID is "unknown" to this decoder whatever its length.
Status Check(const Frame& f, uint32_t id, uint8_t dlc) {
  if (f.id != id) {
    return Status::kUnknownId;
  }
  if (f.dlc != dlc) {
    return Status::kWrongDlc;
  }
  return Status::kOk;
}

Frame EncodeImu(uint32_t id, const ImuVector& v) {
  Frame f = Make(id, 8);
  PutU16Le(&f.data[0], v.seq);
  for (int i = 0; i < 3; ++i) {
    PutI16Le(&f.data[2 + 2 * i], v.raw[i]);
  }
  return f;
}

Status DecodeImu(uint32_t id, const Frame& f, ImuVector* out) {
  const Status s = Check(f, id, 8);
  if (s != Status::kOk) {
    return s;
  }
  ImuVector v;
  v.seq = GetU16Le(&f.data[0]);
  for (int i = 0; i < 3; ++i) {
    v.raw[i] = GetI16Le(&f.data[2 + 2 * i]);
    if (v.raw[i] == kImuInvalidRaw) {
      return Status::kOutOfRange;
    }
  }
  if (out != nullptr) {
    *out = v;
  }
  return Status::kOk;
}

}  // namespace

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kWrongDlc:
      return "wrong_dlc";
    case Status::kUnknownId:
      return "unknown_id";
    case Status::kOutOfRange:
      return "out_of_range";
  }
  return "invalid_status";
}

Status ErrorCounters::Count(Status status) {
  switch (status) {
    case Status::kOk:
      ++ok;
      break;
    case Status::kWrongDlc:
      ++wrong_dlc;
      break;
    case Status::kUnknownId:
      ++unknown_id;
      break;
    case Status::kOutOfRange:
      ++out_of_range;
      break;
  }
  return status;
}

Frame EncodeImuGyro(const ImuVector& v) {
  return EncodeImu(kImuGyroId, v);
}
Frame EncodeImuAccel(const ImuVector& v) {
  return EncodeImu(kImuAccelId, v);
}
Status DecodeImuGyro(const Frame& f, ImuVector* out) {
  return DecodeImu(kImuGyroId, f, out);
}
Status DecodeImuAccel(const Frame& f, ImuVector* out) {
  return DecodeImu(kImuAccelId, f, out);
}

Frame Encode(const TelemetryStatus& m) {
  Frame f = Make(kTelemetryStatusId, 8);
  PutU16Le(&f.data[0], m.seq);
  f.data[2] = static_cast<uint8_t>(m.phase);
  f.data[3] = m.fault_flags;
  PutU32Le(&f.data[4], m.time_ms);
  return f;
}

Status Decode(const Frame& f, TelemetryStatus* out) {
  const Status s = Check(f, kTelemetryStatusId, 8);
  if (s != Status::kOk) {
    return s;
  }
  if (f.data[2] >= kWirePhaseCount || (f.data[3] & ~kFaultKnownMask) != 0) {
    return Status::kOutOfRange;
  }
  if (out != nullptr) {
    out->seq = GetU16Le(&f.data[0]);
    out->phase = static_cast<WirePhase>(f.data[2]);
    out->fault_flags = f.data[3];
    out->time_ms = GetU32Le(&f.data[4]);
  }
  return Status::kOk;
}

Frame Encode(const TelemetryAttitude& m) {
  Frame f = Make(kTelemetryAttitudeId, 8);
  PutI16Le(&f.data[0], m.psi_bam16);
  PutI16Le(&f.data[2], m.theta_bam16);
  PutU16Le(&f.data[4], m.state_index);
  f.data[6] = m.action;
  f.data[7] = 0;
  return f;
}

Status Decode(const Frame& f, TelemetryAttitude* out) {
  const Status s = Check(f, kTelemetryAttitudeId, 8);
  if (s != Status::kOk) {
    return s;
  }
  const uint8_t action = f.data[6];
  if ((action >= kActionCount && action != kNoAction) || f.data[7] != 0) {
    return Status::kOutOfRange;
  }
  if (out != nullptr) {
    out->psi_bam16 = GetI16Le(&f.data[0]);
    out->theta_bam16 = GetI16Le(&f.data[2]);
    out->state_index = GetU16Le(&f.data[4]);
    out->action = action;
  }
  return Status::kOk;
}

Frame Encode(const TelemetryServo& m) {
  Frame f = Make(kTelemetryServoId, 8);
  for (size_t i = 0; i < 2; ++i) {
    PutI16Le(&f.data[2 * i], m.target_bam16[i]);
    PutI16Le(&f.data[4 + 2 * i], m.command_mrad_s[i]);
  }
  return f;
}

Status Decode(const Frame& f, TelemetryServo* out) {
  const Status s = Check(f, kTelemetryServoId, 8);
  if (s != Status::kOk) {
    return s;
  }
  if (out != nullptr) {
    for (size_t i = 0; i < 2; ++i) {
      out->target_bam16[i] = GetI16Le(&f.data[2 * i]);
      out->command_mrad_s[i] = GetI16Le(&f.data[4 + 2 * i]);
    }
  }
  return Status::kOk;
}

Frame Encode(const TelemetryBus& m) {
  Frame f = Make(kTelemetryBusId, 8);
  PutU16Le(&f.data[0], m.tx_frames);
  PutU16Le(&f.data[2], m.rx_frames);
  PutU16Le(&f.data[4], m.rx_errors);
  PutU16Le(&f.data[6], m.lost_frames);
  return f;
}

Status Decode(const Frame& f, TelemetryBus* out) {
  const Status s = Check(f, kTelemetryBusId, 8);
  if (s != Status::kOk) {
    return s;
  }
  if (out != nullptr) {
    out->tx_frames = GetU16Le(&f.data[0]);
    out->rx_frames = GetU16Le(&f.data[2]);
    out->rx_errors = GetU16Le(&f.data[4]);
    out->lost_frames = GetU16Le(&f.data[6]);
  }
  return Status::kOk;
}

Frame Encode(const LockstepSync& m) {
  Frame f = Make(kLockstepSyncId, 5);
  PutU32Le(&f.data[0], m.step);
  f.data[4] = m.data_frames;
  return f;
}

Status Decode(const Frame& f, LockstepSync* out) {
  const Status s = Check(f, kLockstepSyncId, 5);
  if (s != Status::kOk) {
    return s;
  }
  if (out != nullptr) {
    out->step = GetU32Le(&f.data[0]);
    out->data_frames = f.data[4];
  }
  return Status::kOk;
}

Frame Encode(const LockstepDone& m) {
  Frame f = Make(kLockstepDoneId, 6);
  PutU32Le(&f.data[0], m.step);
  f.data[4] = m.data_frames;
  f.data[5] = static_cast<uint8_t>(m.phase);
  return f;
}

Status Decode(const Frame& f, LockstepDone* out) {
  const Status s = Check(f, kLockstepDoneId, 6);
  if (s != Status::kOk) {
    return s;
  }
  if (f.data[5] >= kWirePhaseCount) {
    return Status::kOutOfRange;
  }
  if (out != nullptr) {
    out->step = GetU32Le(&f.data[0]);
    out->data_frames = f.data[4];
    out->phase = static_cast<WirePhase>(f.data[5]);
  }
  return Status::kOk;
}

Frame Encode(const LockstepControl& m) {
  Frame f = Make(kLockstepControlId, 8);
  f.data[0] = static_cast<uint8_t>(m.op);
  f.data[1] = m.version;
  f.data[2] = static_cast<uint8_t>(m.mode);
  f.data[3] = 0;
  PutU32Le(&f.data[4], m.run_id);
  return f;
}

Status Decode(const Frame& f, LockstepControl* out) {
  const Status s = Check(f, kLockstepControlId, 8);
  if (s != Status::kOk) {
    return s;
  }
  const uint8_t op = f.data[0];
  if (op < static_cast<uint8_t>(LockstepOp::kHello) ||
      op > static_cast<uint8_t>(LockstepOp::kAbort) || f.data[1] != kLockstepVersion ||
      f.data[2] > static_cast<uint8_t>(LockstepMode::kRealTime) || f.data[3] != 0) {
    return Status::kOutOfRange;
  }
  if (out != nullptr) {
    out->op = static_cast<LockstepOp>(op);
    out->version = f.data[1];
    out->mode = static_cast<LockstepMode>(f.data[2]);
    out->run_id = GetU32Le(&f.data[4]);
  }
  return Status::kOk;
}

}  // namespace felis::can
