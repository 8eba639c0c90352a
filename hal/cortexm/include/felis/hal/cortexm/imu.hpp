// SPDX-License-Identifier: MIT
// The IMU seam of a Cortex-M board. On the felis robot the IMU is a node on the CAN bus (its
// frames reach the flight loop through the frame port), and so it is under HIL and PIL. A board
// that wires its IMU to the MCU instead (an ICM-42688-P on SPI, data-ready interrupt at 1 kHz)
// returns its driver here; the CAN board then takes samples from it (canbus::CanBoard::
// SetImuDevice) with the same watchdog. The board file defines it.
#pragma once

#include "felis/hal/interfaces.hpp"

namespace felis::hal::cortexm {

// The board's wired IMU, or nullptr when the IMU is on the bus.
ImuDevice* BoardImu();

}  // namespace felis::hal::cortexm
