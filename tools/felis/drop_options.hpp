// SPDX-License-Identifier: MIT
// The drop that every flying command sets up the same way (`felis drop`, `felis plant`,
// `felis pil`): the initial posture, the parameter-file overrides, the seed, the IMU noise and
// the robot randomization, registered once so the commands agree on names, ranges and
// meaning, and the landing printed as `felis drop` prints it. The same options give the same
// robot and the same plant, which is what lets a fall over CAN equal the in-process one.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "commands.hpp"
#include "felis/sim/plant.hpp"
#include "felis/sim/robot_params.hpp"

namespace felis::tools {

struct DropOptions {
  double psi0_deg = 180.0, theta0_deg = 0.0;
  // Replace the parameter file's value when given (CLI11 counts them): no value is "not given".
  double height_m = 0, gravity_m_s2 = 0, dt_s = 0;
  CLI::Option *height = nullptr, *gravity = nullptr, *dt = nullptr;
  std::string noise = "on";
  double randomize_pct = 0;  // robot randomization, as `felis eval --randomize`
  uint64_t seed = 1;
  bool json = false;
};

// Registers --psi0, --theta0, --height, --gravity, --dt, --seed, --noise, --randomize and,
// with json_flag, --json on `app`, writing into *o (which must outlive the parse).
void AddDropOptions(CLI::App& app, DropOptions* o, bool json_flag = true);

// The robot of the drop: the parameter file with the overrides (validated as the file is),
// randomized by --randomize from --seed (sim::RandomizeParams, the draw `felis eval` makes for
// a case from that case's seed), then without IMU noise and bias if --noise off.
sim::RobotParams DropParams(const CommonOptions& common, const DropOptions& o);
sim::DropSetup DropSetupOf(const DropOptions& o);

// Prints the landing: one JSON object with --json (the keys of LandingJson plus psi0_deg,
// theta0_deg and seed), else the human-readable lines. Returns the command's exit status:
// 0 if it landed, 2 if not.
int PrintLanding(const sim::LandingReport& r, const DropOptions& o, const sim::RobotParams& params);

}  // namespace felis::tools
