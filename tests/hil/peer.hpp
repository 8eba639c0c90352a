// SPDX-License-Identifier: MIT
// A minimal CAN peer for the HIL tests, standing in for the plant until `felis plant --can`
// exists: two MIT servos that reply to every command with the commanded position/velocity,
// and an IMU publishing gyro + accel frames. Runs in a forked child.
#pragma once

#include <cstdint>
#include <string>

namespace felis::hil {

struct PeerOptions {
  std::string iface = "vcan0";
  bool imu = true;        // publish IMU frames at 1 kHz (real time mode)
  bool lockstep = false;  // drive a lockstep run instead (steps, then CONTROL end)
  uint32_t lockstep_steps = 0;
  int run_ms = 1000;  // real-time mode: how long to run
};

// Runs the peer; returns the child's exit code (0 = every check in the peer passed).
int RunPeer(const PeerOptions& options);

}  // namespace felis::hil
