// SPDX-License-Identifier: MIT
// Policy tables on the host: export a float Q-table into the firmware's quantized format
// (firmware/include/felis/fw/qtable.hpp), write its deployable form (one action per state),
// and load either form for flight with errors a person can act on. "paper" and "extended" name
// the committed default policies under config/policies/.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "felis/fw/qtable.hpp"
#include "felis/sim/robot_params.hpp"

namespace felis::sim {

struct Policy {
  std::vector<uint8_t> bytes;  // the validated file image (the controller reads it in place)
  fw::QTable table;            // points into bytes: do not copy a Policy, move it
  std::string origin;          // file path
};

// Resolves "paper" / "extended" to the committed files, anything else is a path.
std::string PolicyPath(const std::string& name_or_path);

// Reads, validates (magic, CRC, dimensions) and checks that the table fits this robot: two
// servos with the robot's action levels. Throws std::runtime_error naming the file and fault.
Policy LoadPolicy(const std::string& name_or_path, const RobotParams& params);
Policy PolicyFromBytes(std::vector<uint8_t> bytes, const std::string& origin,
                       const RobotParams& params);

// Quantizes q (num_states x num_actions, row-major) with one scale to int8 if that keeps every
// row's greedy action, else to int16.
std::vector<uint8_t> ExportPolicy(const fw::StateSpace& space, const std::vector<double>& q,
                                  const ControllerParams& controller);

// False for a deployable (action-index) table: it flies like any other, but its QValue is only
// 1 for the stored action and 0 for the rest, so nothing may learn from its values.
bool HoldsQValues(const Policy& policy);
// Throws std::runtime_error naming the file when it is a deployable table; `purpose` says
// what needed the values ("felis improve").
void RequireQValues(const Policy& policy, const std::string& purpose);

// The deployable form of the table (fw::WriteActionTable): per state the action the firmware's
// ArgmaxAction picks, checked state by state after writing.
std::vector<uint8_t> DeployablePolicy(const Policy& policy);

const char* QTableErrorName(fw::QTableError error);

}  // namespace felis::sim
