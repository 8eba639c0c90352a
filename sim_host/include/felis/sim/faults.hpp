// SPDX-License-Identifier: MIT
// Faults of the robot's devices as the flight controller sees them: one schedule, used by the
// in-process loop (bus_loop.hpp: felis drop/eval with --fault) and by the plant as a CAN peer
// (felis plant, felis pil: tools/felis/plant_bus.hpp), so a fault means the same thing on
// both sides of the bus.
//
// The model. The devices are servo 1, servo 2 and the IMU; each puts frames on the bus (an MIT
// reply per servo, a gyro and an accel frame per IMU sample). A fault acts on those device
// frames only: the controller's frames (MIT commands, telemetry) and the lockstep protocol
// (SYNC, DONE, CONTROL) are never faulted.
//   - Silenced device: from its start time on (plant time, s; `release`: the plant's release
//     time, drop.hold_s) it sends nothing. A silent servo's feedback goes stale and a silent
//     IMU's samples stop: the portable CAN board's watchdogs (servo 60 ms, IMU 10 ms,
//     hal/canbus/can_board.hpp) hold both servos safe, and the controller's own staleness
//     checks (servo.command_timeout_s, 10 IMU periods) latch its fault phase.
//   - Frame loss: each device frame is lost with probability `frame_loss`, decided by
//     FrameLost(): a hash of (seed, CAN id, the frame's index in its stream), never a shared
//     random generator, so the same frames are lost whatever the thread count or the order the
//     frames are sent in. The seed is the drop's (DropSetup::seed: the case seed in felis eval).
//     A lost frame is a missing update: an IMU sample needs both its frames, so it is lost when
//     either is; the firmware integrates the gap (fw::Controller counts the periods).
//   - Latency: every device frame that is sent arrives latency_ms later. In lockstep (the
//     in-process loop) it is read at the first controller tick at or after its arrival,
//     LatencyTicks() ticks late, and stamped with that tick's time, as a board stamps what it
//     receives. On a real-time bus the plant queues it that long (plant time).
//
// Spec (ParseFaultSpec, the value of --fault): `none`, or items separated by commas:
//   servo1@T servo2@T imu@T   the device is silent from plant time T s (0 <= T <= 60);
//                             @release: from the release; no @: from 0
//   loss=F                    frame loss fraction, 0 <= F <= 0.99
//   latency=MS                added latency, 0 <= MS <= 1000 ms
// e.g. `servo1@release`, `loss=0.05`, `imu@0.45,latency=2`. A device or key given twice, an
// unknown item or a value out of range is a FaultSpecError naming the item.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace felis::sim {

enum class FaultDevice : uint8_t { kServo1 = 0, kServo2 = 1, kImu = 2 };
inline constexpr int kFaultDevices = 3;
inline constexpr double kMaxFrameLoss = 0.99;
inline constexpr double kMaxLatencyMs = 1000.0;
inline constexpr double kMaxSilenceAtS = 60.0;

// The device of servo index 0 or 1.
constexpr FaultDevice ServoDevice(int servo) {
  return servo == 0 ? FaultDevice::kServo1 : FaultDevice::kServo2;
}
const char* FaultDeviceName(FaultDevice d);  // "servo1", "servo2", "imu"

struct Silence {
  bool on = false;
  bool at_release = false;  // from the plant's release time (at_s unused)
  double at_s = 0.0;        // plant time, s
};

struct FaultSchedule {
  std::array<Silence, kFaultDevices> silence{};
  double frame_loss = 0.0;  // [0, kMaxFrameLoss]
  double latency_ms = 0.0;  // [0, kMaxLatencyMs]

  bool Any() const;
  // True when device d sends nothing at plant time t_s, for a plant released at release_s.
  bool Silenced(FaultDevice d, double t_s, double release_s) const;
  Silence& of(FaultDevice d) { return silence[static_cast<int>(d)]; }
  const Silence& of(FaultDevice d) const { return silence[static_cast<int>(d)]; }
};

// The loss draw of one device frame: true with probability `loss`, a pure function of its
// arguments (SplitMix64 of the seed, the CAN id and the index in the frame's stream).
bool FrameLost(double loss, uint64_t seed, uint32_t can_id, uint64_t stream_index);

// What happens to one device frame.
enum class FrameFate : uint8_t { kSent, kLost, kSilenced };
FrameFate FateOf(const FaultSchedule& f, uint64_t seed, FaultDevice device, uint32_t can_id,
                 uint64_t stream_index, double t_s, double release_s);

// Whole controller ticks (imu_period_us each) a frame sent at a tick waits for: ceil of the
// latency over the period; 0 without latency.
uint32_t LatencyTicks(const FaultSchedule& f, uint32_t imu_period_us);

// Thrown by ParseFaultSpec; what() names the item and why it is refused.
class FaultSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

FaultSchedule ParseFaultSpec(const std::string& spec);
// The canonical spec of f (ParseFaultSpec(FaultSpecText(f)) gives f back); "none" for no fault.
std::string FaultSpecText(const FaultSchedule& f);

}  // namespace felis::sim
