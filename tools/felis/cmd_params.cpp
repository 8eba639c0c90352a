// SPDX-License-Identifier: MIT
#include <cstdio>

#include "commands.hpp"
#include "felis/sim/robot_params.hpp"

namespace felis::tools {

CommandAction AddParamsCommand(CLI::App& app, const CommonOptions& common) {
  auto check = std::make_shared<bool>(false);
  app.add_flag("--check", *check, "validate the --robot file and exit 0 if it is usable");
  return [&common, check]() {
    if (*check) {
      sim::LoadRobotParams(common.robot_params_path);
      std::printf("%s: ok\n", common.robot_params_path.c_str());
      return 0;
    }
    std::printf("%-36s %10s %-18s %s\n", "key", "default", "unit", "range  meaning");
    std::fputs(sim::DescribeRobotParamSchema().c_str(), stdout);
    return 0;
  };
}

}  // namespace felis::tools
