// SPDX-License-Identifier: MIT
// The plant's side of the bus in lockstep, written once for both loops that fly the firmware
// behind the portable CAN board: the in-process bus loop (bus_loop.hpp) and the plant as a CAN
// peer (tools/felis/plant_lockstep.cpp, felis plant --lockstep and felis pil). Per 1 ms step k
// the plant's devices send, in this order, the IMU's gyro and accel frames (sequence k) and
// servo 1's and servo 2's MIT replies (sim::ReplyFromPlant of the plant's feedback), each with
// its fate under the fault schedule (faults.hpp); the controller's MIT commands are applied to
// the plant's servos as the servo decodes them (sim::VelocityFromCommand).
#pragma once

#include <array>
#include <cstdint>
#include <deque>

#include "felis/can/frame.hpp"
#include "felis/can/mit.hpp"
#include "felis/fw/io.hpp"
#include "felis/sim/faults.hpp"
#include "felis/sim/plant.hpp"

namespace felis::sim {

struct DeviceFrame {
  can::Frame frame;
  FaultDevice device = FaultDevice::kImu;
  FrameFate fate = FrameFate::kSent;
};

inline constexpr int kDeviceFramesPerStep = 2 + fw::kNumServos;
using StepFrames = std::array<DeviceFrame, kDeviceFramesPerStep>;

// The device frames of step k at the plant's present state. Stream indices for the loss draw:
// k for each IMU frame (their CAN ids differ), k * kNumServos + servo for the replies (which
// share the controller's reply id). seed: the drop's (DropSetup::seed).
StepFrames DeviceFramesOfStep(const Plant& plant, uint32_t k, const can::MotorConfig* motors,
                              const FaultSchedule& faults, uint64_t seed);

// The latency of faults.hpp in lockstep: a frame put at step k is taken at step
// k + delay_ticks (LatencyTicks), in the order put.
class DeviceDelayLine {
 public:
  explicit DeviceDelayLine(uint32_t delay_ticks) : delay_ticks_(delay_ticks) {}
  void Put(uint32_t k, const can::Frame& f) { line_.push_back({k + delay_ticks_, f}); }
  // The next frame due at step k, if any.
  bool TakeDue(uint32_t k, can::Frame* f) {
    if (line_.empty() || line_.front().due > k) return false;
    *f = line_.front().frame;
    line_.pop_front();
    return true;
  }

 private:
  struct InFlight {
    uint32_t due;
    can::Frame frame;
  };
  uint32_t delay_ticks_;
  std::deque<InFlight> line_;
};

}  // namespace felis::sim
