// SPDX-License-Identifier: MIT
// The two run modes of the plant as a CAN peer: lockstep (plant_lockstep.cpp,
// docs/can.md "Lockstep handshake"; `felis plant --can IFACE --lockstep` and
// `felis pil`) and real time (plant_realtime.cpp: the wall clock paces the 1 kHz IMU, servos
// reply to each command; `felis plant --can IFACE`). Both run over any PlantLink.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "felis/sim/faults.hpp"
#include "felis/sim/plant.hpp"
#include "felis/sim/robot_params.hpp"
#include "plant_bus.hpp"

namespace felis::tools {

// The command line's spellings of a fault schedule (plant_options.hpp turns them into one):
// --fault SPEC, or the older --drop-fraction, --latency-ms and --silence-* options.
struct FaultFlags {
  std::string spec;
  double drop_fraction = 0.0;
  double latency_ms = 0.0;
  int silence_servo = 0;  // 1 or 2; 0 = none
  bool silence_imu = false;
  double silence_at_s = -1.0;
};

struct PlantOptions {
  std::string log_path;
  sim::DropSetup drop;  // initial posture, seed of the IMU bias and noise
  bool lockstep = false;
  int hello_timeout_s = 20;
  int time_scale = 1;       // real time: wall ns per plant ns
  double max_time_s = 0.0;  // stop at this plant time (0 = at the end of the drop)
  // Real time: servos report their state every 1000 / reply_rate_hz IMU periods, as in the
  // in-process loop and lockstep (1000: every 1 ms); 0 = only in answer to each command, as a
  // bare MIT servo does (then the firmware's PD sees feedback one 20 ms servo period old).
  int reply_rate_hz = 1000;
  bool warm_up = true;  // real time: fly a throwaway drop before the clock starts
  // On the plant's device frames (felis/sim/faults.hpp), from fault_flags (CheckPlantOptions).
  sim::FaultSchedule faults;
  uint64_t fault_seed = 1;  // the frame-loss draw's seed: the drop's, as in process
  FaultFlags fault_flags;
  // Lockstep: called at the start of every step (progress reports).
  std::function<void(uint32_t step)> on_step;
};

struct PlantRun {
  sim::LandingReport landing;
  bool cut_short = false;  // ended at max_time_s before the drop ended
  nlohmann::json bus;      // PlantBus::Report() plus the mode's own figures
};

// Both fly one drop over `link` and throw std::runtime_error on a bus or protocol failure.
PlantRun RunLockstep(const sim::RobotParams& params, const PlantOptions& o, PlantLink& link);
PlantRun RunRealTime(const sim::RobotParams& params, const PlantOptions& o, PlantLink& link);

// Waits (at most timeout_s) for the controller's CONTROL hello in `mode`; throws if none
// arrives or the controller announces the other mode.
void WaitHello(PlantBus& bus, bool lockstep, int timeout_s);

}  // namespace felis::tools
