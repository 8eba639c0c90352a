// SPDX-License-Identifier: MIT
// felis export: the deployable form of a policy table (firmware/include/felis/fw/qtable.hpp,
// value type 3): per state only the action the firmware would pick, for a microcontroller's
// flash. The file is written whole under a temporary name and renamed, so a failed export
// leaves no partial file at --out.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "commands.hpp"
#include "felis/sim/policy_file.hpp"
#include "policy_load.hpp"

namespace felis::tools {
namespace {

struct ExportOptions {
  std::string policy, out;
};

const char* ValueTypeName(uint8_t value_type) {
  switch (value_type) {
    case fw::kValueInt8:
      return "int8 Q values";
    case fw::kValueInt16:
      return "int16 Q values";
    case fw::kValueAction:
      return "already deployable";
    default:
      return "unknown values";
  }
}

}  // namespace

CommandAction AddExportCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<ExportOptions>();
  app.add_option("--policy", o->policy,
                 "table to export: paper, extended or a table file (either form; a deployable "
                 "one is copied unchanged)")
      ->required();
  app.add_option("--out", o->out,
                 "deployable file to write (one action index per state; flown by drop, eval, "
                 "demo and the firmware, refused by improve); replaced only once complete")
      ->required();
  return [&common, o]() {
    const sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    const sim::Policy policy = LoadPolicyFile(o->policy, params);  // names the file on error
    const std::vector<uint8_t> bytes = sim::DeployablePolicy(policy);
    try {
      WriteFileAtomic(o->out, std::string(bytes.begin(), bytes.end()));
    } catch (const std::exception& e) {
      throw std::runtime_error(o->out + ": cannot write the deployable table (" + e.what() + ")");
    }
    std::printf(
        "%s (%u states x %u actions, %s, %zu bytes) -> %s (one action per state, %zu "
        "bytes)\n",
        policy.origin.c_str(), static_cast<unsigned>(policy.table.num_states),
        static_cast<unsigned>(policy.table.num_actions), ValueTypeName(policy.table.value_type),
        policy.bytes.size(), o->out.c_str(), bytes.size());
    return 0;
  };
}

}  // namespace felis::tools
