// SPDX-License-Identifier: MIT
// Loading a policy table for a command: sim::LoadPolicy's checks, with a file that cannot be
// read (missing, a directory, no permission) named together with the reason.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "felis/sim/file_read.hpp"
#include "felis/sim/policy_file.hpp"

namespace felis::tools {

inline sim::Policy LoadPolicyFile(const std::string& name_or_path, const sim::RobotParams& params) {
  const std::string path = sim::PolicyPath(name_or_path);
  const std::string bytes = sim::ReadWholeFile(path, "policy file");
  return sim::PolicyFromBytes(std::vector<uint8_t>(bytes.begin(), bytes.end()), path, params);
}

}  // namespace felis::tools
