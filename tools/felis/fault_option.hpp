// SPDX-License-Identifier: MIT
// --fault SPEC of the commands that fly the firmware in process (felis drop, felis eval): the
// device faults of felis/sim/faults.hpp, the schedule `felis plant` and `felis pil` apply on the
// bus. Checked before any work; a bad spec is an error naming the option.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "felis/sim/faults.hpp"

namespace felis::tools {

inline constexpr const char* kFaultHelp =
    "device faults the controller flies with: none, or comma-separated servo1@T, servo2@T, "
    "imu@T (the device sends nothing from plant time T s, or @release, or without @ from 0), "
    "loss=F (each IMU and servo frame lost with probability F, deterministic from the seed), "
    "latency=MS (frames arrive MS ms late, whole 1 ms ticks); the firmware then flies behind "
    "its CAN board, whose watchdogs and the controller's fault phase react as on the bus";

inline CLI::Option* AddFaultOption(CLI::App& app, std::string* spec) {
  return app.add_option("--fault", *spec, kFaultHelp);
}

// The schedule of a --fault value ("" when not given: none). Throws std::invalid_argument
// naming the option for a bad spec.
inline sim::FaultSchedule FaultOfOption(const std::string& spec) {
  if (spec.empty()) return {};
  try {
    return sim::ParseFaultSpec(spec);
  } catch (const sim::FaultSpecError& e) {
    throw std::invalid_argument("--fault: " + std::string(e.what()));
  }
}

}  // namespace felis::tools
