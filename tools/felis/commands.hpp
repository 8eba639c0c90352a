// SPDX-License-Identifier: MIT
// Subcommands of `felis`: each registers its options on the app and returns its action.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace felis::tools {

// What a subcommand does once its options are parsed: returns the exit status.
using CommandAction = std::function<int()>;

// Options every physics command shares: the robot parameter file and overrides of it.
struct CommonOptions {
  std::string robot_params_path;
};

CommandAction AddDropCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddParamsCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddTrainCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddImproveCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddEvalCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddDemoCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddPlanCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddPlantCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddExportCommand(CLI::App& app, const CommonOptions& common);
CommandAction AddPilCommand(CLI::App& app, const CommonOptions& common);

}  // namespace felis::tools
