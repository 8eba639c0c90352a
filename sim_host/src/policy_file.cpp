// SPDX-License-Identifier: MIT
#include "felis/sim/policy_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "felis/hal/sim/sim_board.hpp"

namespace felis::sim {

const char* QTableErrorName(fw::QTableError error) {
  switch (error) {
    case fw::QTableError::kOk:
      return "ok";
    case fw::QTableError::kTooSmall:
      return "file too small for a table header";
    case fw::QTableError::kBadMagic:
      return "not a felis Q-table (bad magic)";
    case fw::QTableError::kBadVersion:
      return "unsupported table version";
    case fw::QTableError::kBadSize:
      return "size does not match the header (truncated?)";
    case fw::QTableError::kBadCrc:
      return "CRC mismatch (corrupt file)";
    case fw::QTableError::kBadDims:
      return "invalid state space";
    case fw::QTableError::kBadActions:
      return "invalid action set";
    case fw::QTableError::kBadField:
      return "invalid header field";
    case fw::QTableError::kBadAction:
      return "stored action out of range";
  }
  return "unknown error";
}

std::string PolicyPath(const std::string& name_or_path) {
  if (name_or_path == "paper" || name_or_path == "extended") {
    return std::string(FELIS_SOURCE_DIR) + "/config/policies/" + name_or_path + ".qtab";
  }
  return name_or_path;
}

Policy PolicyFromBytes(std::vector<uint8_t> bytes, const std::string& origin,
                       const RobotParams& params) {
  Policy p;
  p.bytes = std::move(bytes);
  p.origin = origin;
  const fw::QTableError err = fw::ParseQTable(p.bytes.data(), p.bytes.size(), &p.table);
  if (err != fw::QTableError::kOk) {
    throw std::runtime_error(origin + ": refused policy table: " + QTableErrorName(err));
  }
  const auto& levels = params.controller.action_levels_deg;
  if (p.table.num_levels != levels.size()) {
    throw std::runtime_error(origin + ": table has " + std::to_string(p.table.num_levels) +
                             " action levels per servo, the robot has " +
                             std::to_string(levels.size()));
  }
  for (int s = 0; s < fw::kNumServos; ++s) {
    for (size_t l = 0; l < levels.size(); ++l) {
      const double got = hal::sim::SimBoard::RadFromAngle(p.table.levels[s][l]) * 180.0 / M_PI;
      if (std::fabs(got - levels[l]) > 0.01) {
        throw std::runtime_error(origin + ": table's level " + std::to_string(l) + " of servo " +
                                 std::to_string(s + 1) + " is " + std::to_string(got) +
                                 " deg, the robot's is " + std::to_string(levels[l]));
      }
    }
  }
  return p;
}

bool HoldsQValues(const Policy& policy) {
  return policy.table.value_type != fw::kValueAction;
}

void RequireQValues(const Policy& policy, const std::string& purpose) {
  if (!HoldsQValues(policy)) {
    throw std::runtime_error(policy.origin +
                             ": a deployable table: it holds actions only, no Q values; " +
                             purpose + " needs the Q-value table it was exported from");
  }
}

std::vector<uint8_t> DeployablePolicy(const Policy& policy) {
  std::vector<uint8_t> out(fw::ActionTableBytes(policy.table));
  if (out.empty() || fw::WriteActionTable(policy.table, out.data(), out.size()) != out.size()) {
    throw std::logic_error(policy.origin + ": the deployable form could not be written");
  }
  // Equal by construction (the writer stores the firmware's own argmax); checked, since a
  // deployable file that decided differently would fly untested actions.
  fw::QTable check;
  if (fw::ParseQTable(out.data(), out.size(), &check) != fw::QTableError::kOk) {
    throw std::logic_error(policy.origin + ": the deployable form does not parse");
  }
  for (uint32_t s = 0; s < policy.table.num_states; ++s) {
    if (fw::ArgmaxAction(check, s) != fw::ArgmaxAction(policy.table, s)) {
      throw std::logic_error(policy.origin + ": the deployable form changed the action of state " +
                             std::to_string(s));
    }
  }
  return out;
}

Policy LoadPolicy(const std::string& name_or_path, const RobotParams& params) {
  const std::string path = PolicyPath(name_or_path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open policy file");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  return PolicyFromBytes(std::move(bytes), path, params);
}

std::vector<uint8_t> ExportPolicy(const fw::StateSpace& space, const std::vector<double>& q,
                                  const ControllerParams& controller) {
  fw::QTableSpec spec;
  spec.space = space;
  spec.num_levels = static_cast<uint8_t>(controller.action_levels_deg.size());
  for (int s = 0; s < fw::kNumServos; ++s) {
    for (size_t l = 0; l < controller.action_levels_deg.size(); ++l) {
      spec.levels_ba[s][l] = static_cast<int32_t>(
          hal::sim::SimBoard::AngleFromRad(controller.action_levels_deg[l] * M_PI / 180.0).raw());
    }
  }
  double max_abs = 0;
  for (double v : q) max_abs = std::max(max_abs, std::fabs(v));
  const size_t actions = static_cast<size_t>(spec.num_levels) * spec.num_levels;
  // int8 halves the flash a table needs; use it when it keeps every row's greedy action (the
  // firmware breaks ties towards the lowest index, as QFunction::Greedy does), else int16.
  std::vector<int16_t> raws(q.size());
  for (const int limit : {127, 32767}) {
    const double scale = max_abs > 0 ? max_abs / limit : 1.0;  // Q value per raw count
    spec.value_type = limit == 127 ? fw::kValueInt8 : fw::kValueInt16;
    spec.scale_q16 = std::max<int32_t>(1, static_cast<int32_t>(std::lround(scale * 65536.0)));
    for (size_t i = 0; i < q.size(); ++i) {
      raws[i] = static_cast<int16_t>(std::clamp<long>(std::lround(q[i] / scale), -limit, limit));
    }
    bool same = true;
    for (size_t row = 0; row + actions <= q.size() && same; row += actions) {
      size_t best_q = 0, best_raw = 0;
      for (size_t a = 1; a < actions; ++a) {
        if (q[row + a] > q[row + best_q]) best_q = a;
        if (raws[row + a] > raws[row + best_raw]) best_raw = a;
      }
      same = best_q == best_raw;
    }
    if (same) break;
  }
  std::vector<uint8_t> out(fw::QTableBytes(spec));
  const size_t n = fw::WriteQTable(spec, raws.data(), raws.size(), out.data(), out.size());
  if (n == 0) throw std::runtime_error("export: the table does not fit the firmware format");
  out.resize(n);
  return out;
}

}  // namespace felis::sim
