// SPDX-License-Identifier: MIT
// The one seam between the portable CAN board (can_board.hpp) and a CAN peripheral: send a
// frame, receive a frame, tell the time. ArduPilot's AP_HAL::CANIface is the model: protocol
// code lives above this interface, one driver per port below it.
//
// Ports in felis: hal/socketcan (a Linux CAN_RAW socket, with the candump log), the Cortex-M
// boards' drivers (hal/cortexm: a real board's CAN controller, or under QEMU the slcan serial
// transport to the simulator). Writing one for a new board: docs/porting.md.
//
// Memory and time model: a port owns its queues (fixed size, no heap). Every call is made
// from one thread (the control loop); an interrupt-driven driver fills its RX queue in the
// ISR and drains its TX queue there, single producer / single consumer. NowUs is monotonic and
// wraps at 2^32 us (71.6 min): users take differences in uint32_t, never compare absolutes.
#ifndef FELIS_HAL_CANBUS_FRAME_PORT_HPP_
#define FELIS_HAL_CANBUS_FRAME_PORT_HPP_

#include <cstdint>

#include "felis/can/frame.hpp"

namespace felis::hal::canbus {

class FramePort {
 public:
  // Queues one classic standard-ID frame for transmission. Returns false when it was not
  // accepted (TX queue full, port down); the frame is then lost and the caller counts it.
  virtual bool Send(const can::Frame& frame) = 0;
  // Takes the oldest received frame into *frame, waiting up to wait_us for one (0: only look).
  // Returns false when none arrived in time; *frame is then unchanged. Frames that are not
  // data frames (error frames, remote or extended frames) are the port's business and never
  // returned.
  virtual bool Receive(can::Frame* frame, uint32_t wait_us) = 0;
  // Monotonic microseconds of this port's clock.
  virtual uint32_t NowUs() = 0;
  // True while the port cannot carry frames (interface down, bus-off).
  virtual bool IsDown() { return false; }
  // End of a control tick: a port that buffers (its TX queue, a log) pushes it out here.
  virtual void Flush() {}

 protected:
  ~FramePort() = default;
};

}  // namespace felis::hal::canbus

#endif  // FELIS_HAL_CANBUS_FRAME_PORT_HPP_
