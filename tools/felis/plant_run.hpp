// SPDX-License-Identifier: MIT
// The two run modes of `felis plant --can IFACE` (cmd_plant.cpp parses the options):
// lockstep (plant_lockstep.cpp, docs/can.md "Lockstep handshake") and real time
// (plant_realtime.cpp: the wall clock paces the 1 kHz IMU, servos reply to each command).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "felis/sim/plant.hpp"
#include "felis/sim/robot_params.hpp"
#include "plant_bus.hpp"

namespace felis::tools {

struct PlantOptions {
  std::string iface, log_path;
  double psi0_deg = 180.0, theta0_deg = 0.0;
  uint64_t seed = 1;
  bool lockstep = false;
  int hello_timeout_s = 20;
  int time_scale = 1;       // real time: wall ns per plant ns
  double max_time_s = 0.0;  // stop at this plant time (0 = at the end of the drop)
  // Real time: servos report their state every 1000 / reply_rate_hz IMU periods, as in the
  // in-process loop and lockstep (1000: every 1 ms); 0 = only in answer to each command, as a
  // bare MIT servo does (then the firmware's PD sees feedback one 20 ms servo period old).
  int reply_rate_hz = 1000;
  bool warm_up = true;  // real time: fly a throwaway drop before the clock starts
  FaultOptions faults;
};

struct PlantRun {
  sim::LandingReport landing;
  bool cut_short = false;  // ended at max_time_s before the drop ended
  nlohmann::json bus;      // PlantBus::Report() plus the mode's own figures
};

// Both throw std::runtime_error on a bus or protocol failure.
PlantRun RunLockstep(const sim::RobotParams& params, const PlantOptions& o);
PlantRun RunRealTime(const sim::RobotParams& params, const PlantOptions& o);

// Waits (at most timeout_s) for the controller's CONTROL hello in `mode`; throws if none
// arrives or the controller announces the other mode.
void WaitHello(PlantBus& bus, bool lockstep, int timeout_s);

}  // namespace felis::tools
