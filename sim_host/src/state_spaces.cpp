// SPDX-License-Identifier: MIT
#include "felis/sim/state_spaces.hpp"

#include <stdexcept>

namespace felis::sim {
namespace {

// Degrees to a binary angle's signed raw value (2^32 per turn).
int32_t DegToBa(double deg) {
  return static_cast<int32_t>(deg / 360.0 * 4294967296.0);
}
uint32_t WidthBa(double deg) {
  return static_cast<uint32_t>(deg / 360.0 * 4294967296.0);
}

}  // namespace

fw::StateSpace ExtendedStateSpace() {
  fw::StateSpace s;
  s.num_dims = 5;
  s.dim[0] = {fw::Feature::kPsi, true, 16, INT32_MIN, 1u << 28};
  s.dim[1] = {fw::Feature::kPsi, false, 8, DegToBa(-22.5), WidthBa(5.625)};
  s.dim[2] = {fw::Feature::kTheta, false, 2, DegToBa(-22.5), WidthBa(22.5)};
  s.dim[3] = {fw::Feature::kJoint1, false, 5, DegToBa(-112.5), WidthBa(45.0)};
  s.dim[4] = {fw::Feature::kJoint2, false, 5, DegToBa(-112.5), WidthBa(45.0)};
  return s;
}

const std::vector<NamedStateSpace>& StateSpaces() {
  static const std::vector<NamedStateSpace> kSpaces = {
      {"paper", "the seed paper's: psi x theta", fw::PaperStateSpace},
      {"extended", "psi x psi near upright x sign of theta x joint angles", ExtendedStateSpace}};
  return kSpaces;
}

std::vector<std::string> StateSpaceNames() {
  std::vector<std::string> names;
  for (const NamedStateSpace& s : StateSpaces()) names.emplace_back(s.name);
  return names;
}

fw::StateSpace StateSpaceByName(const std::string& name) {
  std::string known;
  for (const NamedStateSpace& s : StateSpaces()) {
    if (name == s.name) return s.make();
    known += (known.empty() ? "" : ", ") + std::string(s.name);
  }
  throw std::invalid_argument("no state space '" + name + "' (known: " + known + ")");
}

}  // namespace felis::sim
