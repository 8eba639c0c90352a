// SPDX-License-Identifier: MIT
// Subcommands of `felis`: each registers its options on the app and returns its runner.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace felis::tools {

using Runner = std::function<int()>;

// Options every physics command shares: the robot parameter file and overrides of it.
struct CommonOptions {
  std::string robot_params_path;
};

Runner AddDropCommand(CLI::App& app, const CommonOptions& common);
Runner AddParamsCommand(CLI::App& app, const CommonOptions& common);
Runner AddTrainCommand(CLI::App& app, const CommonOptions& common);
Runner AddImproveCommand(CLI::App& app, const CommonOptions& common);
Runner AddEvalCommand(CLI::App& app, const CommonOptions& common);
Runner AddDemoCommand(CLI::App& app, const CommonOptions& common);
Runner AddPlanCommand(CLI::App& app, const CommonOptions& common);
Runner AddPlantCommand(CLI::App& app, const CommonOptions& common);
Runner AddExportCommand(CLI::App& app, const CommonOptions& common);
Runner AddPilCommand(CLI::App& app, const CommonOptions& common);

}  // namespace felis::tools
