// SPDX-License-Identifier: MIT
// The felis CAN identifier plan (standard 11-bit IDs). dbc/felis.dbc describes every frame
// below; docs/can.md explains the lockstep handshake.
//
// Lower ID = higher arbitration priority: servo replies and commands first, then the IMU, then
// telemetry. The lockstep frames take the lowest priority on purpose: a CAN controller that
// sends its pending mailboxes in ID order still puts a tick's SYNC/DONE after that tick's data.
#pragma once

#include <cstdint>

namespace felis::can {

// MIT Mini Cheetah protocol: commands go to the servo's node ID, every servo replies on the
// master ID with its node ID in data[0] (Ben Katz's motor controller firmware, CubeMars MIT
// mode). Node IDs are configuration (MotorConfig::node_id); these are the defaults.
inline constexpr uint32_t kMitMasterId = 0x000;
inline constexpr uint32_t kServo1NodeId = 0x001;  // waist servo 1: front body about its y
inline constexpr uint32_t kServo2NodeId = 0x002;  // waist servo 2: rear body about its z

// IMU (the robot's own sensor; published by the plant in HIL). One sample = two frames that
// share a sequence number.
inline constexpr uint32_t kImuGyroId = 0x020;
inline constexpr uint32_t kImuAccelId = 0x021;

// Firmware telemetry.
inline constexpr uint32_t kTelemetryStatusId = 0x100;
inline constexpr uint32_t kTelemetryAttitudeId = 0x101;
inline constexpr uint32_t kTelemetryServoId = 0x102;
inline constexpr uint32_t kTelemetryBusId = 0x103;

// Lockstep HIL handshake (plant <-> controller).
inline constexpr uint32_t kLockstepSyncId = 0x7F0;     // plant -> controller: tick k ready
inline constexpr uint32_t kLockstepDoneId = 0x7F1;     // controller -> plant: tick k answered
inline constexpr uint32_t kLockstepControlId = 0x7F2;  // either way: hello / start / end
// How long either side waits for the other's next lockstep frame before giving up. Lockstep has
// no deadline; a VM sharing its host's cores has stalled for more than 100 ms.
inline constexpr int kLockstepStepTimeoutMs = 2000;

}  // namespace felis::can
