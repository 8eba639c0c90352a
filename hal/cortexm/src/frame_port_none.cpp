// SPDX-License-Identifier: MIT
// No frame port: a board without a CAN peripheral (the flight image then reports it and
// exits). Boards name their driver in toolchain/boards/<board>.cmake.
#include "felis/hal/cortexm/frame_port.hpp"

namespace felis::hal::cortexm {

canbus::FramePort* BoardFramePort() {
  return nullptr;
}

FlightClock BoardFlightClock() {
  return FlightClock::kRealTime;
}

}  // namespace felis::hal::cortexm
