// SPDX-License-Identifier: MIT
// The options of the plant as a CAN peer that `felis plant` and `felis pil` share: its candump
// log, the fault injection that applies in lockstep (drop fraction, silencing), the end of the
// run and the wait for the controller. Registered once, checked once.
#pragma once

#include <CLI/CLI.hpp>

#include "plant_run.hpp"

namespace felis::tools {

// Registers --log, --hello-timeout, --max-time-s, --drop-fraction, --silence-servo,
// --silence-imu and --silence-at-s on `app`, writing into *o (which must outlive the parse).
// Returns the --silence-at-s option, for CheckPlantOptions.
CLI::Option* AddPlantOptions(CLI::App& app, PlantOptions* o);

// Throws CLI::ValidationError for combinations that make no sense: silencing without a time
// (or a time without silencing), and the real-time-only options (--latency-ms, --time-scale)
// with --lockstep.
void CheckPlantOptions(const PlantOptions& o, const CLI::Option* silence_at);

}  // namespace felis::tools
