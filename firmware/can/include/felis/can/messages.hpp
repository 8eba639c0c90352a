// SPDX-License-Identifier: MIT
// felis' own frames: IMU samples, firmware telemetry and the lockstep HIL handshake. All are
// little-endian (Intel) and described in dbc/felis.dbc; IDs are in ids.hpp. Each Decode*
// checks ID, then DLC, then value ranges, in that order, and leaves *out untouched on error.
#pragma once

#include <cstdint>

#include "felis/can/frame.hpp"
#include "felis/can/ids.hpp"

namespace felis::can {

// The ICM-42688-P reads -32768 (0x8000) in a data register whose sample is invalid (sensor off
// or not ready), so that value is rejected as out of range; real samples clip at +-32767.
inline constexpr int16_t kImuInvalidRaw = -32768;

// One IMU vector (gyro 16.4 LSB/dps or accel 2048 LSB/g, raw int16 counts in the IMU's axes =
// front body axes) with the sample's sequence number; gyro and accel of one sample share it.
// Layout: seq u16 | x i16 | y i16 | z i16, DLC 8.
struct ImuVector {
  uint16_t seq = 0;
  int16_t raw[3] = {};
};

Frame EncodeImuGyro(const ImuVector& v);
Frame EncodeImuAccel(const ImuVector& v);
Status DecodeImuGyro(const Frame& f, ImuVector* out);
Status DecodeImuAccel(const Frame& f, ImuVector* out);

// The firmware phase (fw::Phase) as telemetry and DONE carry it: the same four values, fixed
// on the wire (dbc/felis.dbc); hal/canbus ToWirePhase() converts, and checks they agree.
enum class WirePhase : uint8_t { kHeld = 0, kFalling = 1, kLanded = 2, kFault = 3 };
inline constexpr uint8_t kWirePhaseCount = 4;

// Fault flags (bit set = fault active). Bits above kFaultKnownMask are reserved and must be 0.
inline constexpr uint8_t kFaultImuStale = 1U << 0;
inline constexpr uint8_t kFaultServo1Stale = 1U << 1;
inline constexpr uint8_t kFaultServo2Stale = 1U << 2;
inline constexpr uint8_t kFaultBusDown = 1U << 3;       // interface down or bus-off
inline constexpr uint8_t kFaultDecodeErrors = 1U << 4;  // decoder error counters increased
inline constexpr uint8_t kFaultController = 1U << 5;    // another firmware fault (e.g. bad table)
inline constexpr uint8_t kFaultKnownMask = 0x3F;

// 0x100, DLC 8: seq u16 | phase u8 | fault_flags u8 | time_ms u32.
struct TelemetryStatus {
  uint16_t seq = 0;
  WirePhase phase = WirePhase::kHeld;
  uint8_t fault_flags = 0;
  uint32_t time_ms = 0;
};

// 0x101, DLC 8: psi i16 | theta i16 | state_index u16 | action u8 | reserved u8 (0). Angles
// are the top 16 bits of the firmware's 32-bit binary angles (1 LSB = 360/65536 deg); the
// state index is the policy's last quantized state (saturated at 65535); action is 0..24 or
// kNoAction.
inline constexpr uint8_t kActionCount = 25;
inline constexpr uint8_t kNoAction = 0xFF;
struct TelemetryAttitude {
  int16_t psi_bam16 = 0;
  int16_t theta_bam16 = 0;
  uint16_t state_index = 0;
  uint8_t action = kNoAction;
};

// 0x102, DLC 8: target1 i16 | target2 i16 (binary angle, top 16 bits) | cmd1 i16 | cmd2 i16
// (servo velocity command, mrad/s).
struct TelemetryServo {
  int16_t target_bam16[2] = {};
  int16_t command_mrad_s[2] = {};
};

// 0x103, DLC 8: wrapping 16-bit counters of the controller's bus: tx | rx | rx_errors | lost.
struct TelemetryBus {
  uint16_t tx_frames = 0;
  uint16_t rx_frames = 0;
  uint16_t rx_errors = 0;
  uint16_t lost_frames = 0;
};

Frame Encode(const TelemetryStatus& m);
Frame Encode(const TelemetryAttitude& m);
Frame Encode(const TelemetryServo& m);
Frame Encode(const TelemetryBus& m);
Status Decode(const Frame& f, TelemetryStatus* out);
Status Decode(const Frame& f, TelemetryAttitude* out);
Status Decode(const Frame& f, TelemetryServo* out);
Status Decode(const Frame& f, TelemetryBus* out);

// Lockstep (docs/can.md). SYNC 0x7F0, DLC 5: step u32 | data_frames u8 (frames
// the plant sent for this step before SYNC). DONE 0x7F1, DLC 6: step u32 | data_frames u8
// (controller frames sent for this step before DONE) | phase u8 (0..3).
// CONTROL 0x7F2, DLC 8: op u8 (1..4) | version u8 | mode u8 (0..1) | reserved u8 (0) | run u32.
struct LockstepSync {
  uint32_t step = 0;
  uint8_t data_frames = 0;
};
struct LockstepDone {
  uint32_t step = 0;
  uint8_t data_frames = 0;
  WirePhase phase = WirePhase::kHeld;
};
enum class LockstepOp : uint8_t { kHello = 1, kStart = 2, kEnd = 3, kAbort = 4 };
enum class LockstepMode : uint8_t { kLockstep = 0, kRealTime = 1 };
inline constexpr uint8_t kLockstepVersion = 1;
struct LockstepControl {
  LockstepOp op = LockstepOp::kHello;
  uint8_t version = kLockstepVersion;
  LockstepMode mode = LockstepMode::kLockstep;
  uint32_t run_id = 0;
};

Frame Encode(const LockstepSync& m);
Frame Encode(const LockstepDone& m);
Frame Encode(const LockstepControl& m);
Status Decode(const Frame& f, LockstepSync* out);
Status Decode(const Frame& f, LockstepDone* out);
Status Decode(const Frame& f, LockstepControl* out);

}  // namespace felis::can
