// SPDX-License-Identifier: MIT
// The controller's end of an in-memory bus (a hal::canbus::FramePort for host code and tests):
// what the plant queues in `to_controller` comes in, what the board sends goes to `to_plant`.
// The board runs in lockstep, so its clock is the step count; this port's clock only paces a
// wait (a wait for a frame that is not there advances it). Never fails a send.
#pragma once

#include <deque>

#include "felis/can/frame.hpp"
#include "felis/hal/canbus/frame_port.hpp"

namespace felis::sim {

class MemoryFramePort final : public hal::canbus::FramePort {
 public:
  bool Send(const can::Frame& f) override {
    to_plant.push_back(f);
    return true;
  }
  bool Receive(can::Frame* f, uint32_t wait_us) override {
    if (to_controller.empty()) {
      now_us_ += wait_us;
      return false;
    }
    *f = to_controller.front();
    to_controller.pop_front();
    return true;
  }
  uint32_t NowUs() override { return now_us_; }

  std::deque<can::Frame> to_controller, to_plant;

 private:
  uint32_t now_us_ = 0;
};

}  // namespace felis::sim
