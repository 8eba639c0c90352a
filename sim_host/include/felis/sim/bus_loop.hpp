// SPDX-License-Identifier: MIT
// The closed loop in process with the firmware behind the portable CAN board: the same
// fw::Controller, hal::Runner and hal::canbus::CanBoard (lockstep) that felis-fw and the
// Cortex-M images run, over an in-memory bus whose far end is the Bullet plant's devices
// (device_bus.hpp, shared with `felis plant --lockstep`). What reaches the controller is what
// the fault schedule params.faults lets through (faults.hpp): a silenced servo's replies stop
// and the board's watchdog, then the controller's fault phase, react as on the bus; a lost
// frame is a missing update for its tick; latency delays frames by whole ticks.
//
// Per step k: the plant's device frames that are sent (and due, with latency) go on the bus,
// then SYNC(k, their count); the board drains to the SYNC, runs its watchdogs, the runner
// ticks the controller, the board sends its commands, telemetry and DONE(k); the plant
// applies the MIT commands and steps one IMU period. Without faults this flies the same
// firmware inputs as FlyClosedLoop's hal/sim board, so the landing is the same bit for bit
// (a test checks it). Memory: the two frame queues of the bus and the delay line, a few
// frames per tick; time: the codec on about 10 frames per tick, small beside the physics.
#pragma once

#include "felis/sim/closed_loop.hpp"

namespace felis::sim {

// As FlyClosedLoop, whatever params.faults holds (none included); flight.bus says what the bus
// did. Throws std::runtime_error if the controller refuses the table.
Flight FlyOverBus(const RobotParams& params, const DropSetup& setup, const Policy& policy,
                  const FlightObserver& observer = {}, fw::ActionSelector* selector = nullptr);

}  // namespace felis::sim
