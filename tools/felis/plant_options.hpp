// SPDX-License-Identifier: MIT
// The options of the plant as a CAN peer that `felis plant` and `felis pil` share: its candump
// log, the fault schedule on its device frames (--fault SPEC, felis/sim/faults.hpp, as
// `felis drop/eval --fault`; or the older spellings --drop-fraction, --silence-servo,
// --silence-imu, --silence-at-s), the end of the run and the wait for the controller.
// Registered once, checked once.
#pragma once

#include <CLI/CLI.hpp>

#include "plant_run.hpp"

namespace felis::tools {

// Registers --log, --hello-timeout, --max-time-s, --fault, --drop-fraction, --silence-servo,
// --silence-imu and --silence-at-s on `app`, writing into *o (which must outlive the parse).
// Returns the --silence-at-s option, for CheckPlantOptions.
CLI::Option* AddPlantOptions(CLI::App& app, PlantOptions* o);

// Throws CLI::ValidationError for combinations that make no sense (silencing without a time,
// or a time without silencing; --time-scale with --lockstep) and for a bad --fault SPEC (the
// message names the option); then sets o->faults from o->fault_flags.
void CheckPlantOptions(PlantOptions* o, const CLI::Option* silence_at);

}  // namespace felis::tools
