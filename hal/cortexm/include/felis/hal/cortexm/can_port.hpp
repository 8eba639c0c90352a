// SPDX-License-Identifier: MIT
// Seam for the board's CAN peripheral driver (servos and IMU on a real robot speak CAN, see
// DESIGN.md section 5). A real board implements these functions in its own source file (e.g.
// can_port_stm32_bxcan.cpp for the STM32F405's bxCAN1: 1 Mbit/s, one RX FIFO, filters for the
// servo reply and IMU ids) and links it instead of can_port_none.cpp. The QEMU MPS2 boards have
// no CAN controller, so today's images link the null port: Send fails and nothing is received.
// Frames are felis::can::Frame (classic 11-bit ids; the codec in firmware/can encodes and
// decodes them: MIT servo protocol, IMU, telemetry); no allocation, ISR-safe
// single-producer/single-consumer queues belong inside the driver.
#pragma once

#include <cstdint>

#include "felis/can/frame.hpp"

namespace felis::hal::cortexm {

// Brings the controller up at bitrate_bps; false if the board has no CAN peripheral.
bool CanPortInit(uint32_t bitrate_bps);
// Queues a frame for transmission; false if the TX mailboxes are full or there is no port.
bool CanPortSend(const can::Frame& frame);
// Pops one received frame into *frame; false if none is waiting.
bool CanPortReceive(can::Frame* frame);

}  // namespace felis::hal::cortexm
