// SPDX-License-Identifier: MIT
// The board's CAN frame port: the one driver per board that carries canbus::FramePort
// (hal/canbus/frame_port.hpp) for the flight loop. Which driver an image links is set by the
// board file (toolchain/boards/<board>.cmake, FELIS_BOARD_FRAME_PORT); docs/porting.md says
// how to write one for a new CAN peripheral (e.g. bxCAN on an STM32F303K8).
//
// Memory model: the driver owns its queues statically; BoardFramePort() may be called more
// than once and returns the same port. Interrupt handlers of the driver fill the RX queue and
// drain the TX queue; the port's methods are called from thread mode only.
#pragma once

#include "felis/hal/canbus/frame_port.hpp"

namespace felis::hal::cortexm {

// How the flight loop is clocked on this board.
enum class FlightClock : uint8_t {
  kRealTime,  // the board's own 1 kHz time base (SysTick): a robot on a real bus
  kLockstep,  // the simulator's SYNC frames: the QEMU processor-in-the-loop port
};

// Brings the port up (first call) and returns it; nullptr when the board has no CAN port.
canbus::FramePort* BoardFramePort();
FlightClock BoardFlightClock();

}  // namespace felis::hal::cortexm
