// SPDX-License-Identifier: MIT
#include "felis/sim/symmetry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace felis::sim {
namespace {

// For v -> -v, bin b = [lo + b w, lo + (b + 1) w) maps to bin (-2 lo / w - 1 - b): whole
// when 2 lo is a multiple of w, and in range (non-wrapping) when the bins straddle zero evenly.
bool Symmetric(const fw::StateDim& d) {
  const int64_t two_lo = 2 * int64_t{d.lo};
  if (two_lo % int64_t{d.width} != 0) {
    return false;
  }
  return d.wrap || two_lo + int64_t{d.bins} * d.width == 0;
}

uint16_t MirrorBin(const fw::StateDim& d, uint16_t b) {
  const int64_t k = -2 * int64_t{d.lo} / int64_t{d.width} - 1 - b;
  const int64_t n = d.bins;
  return static_cast<uint16_t>(((k % n) + n) % n);
}

}  // namespace

bool MirrorNegates(fw::Feature f) {
  using fw::Feature;
  return f == Feature::kPsi || f == Feature::kJoint2 || f == Feature::kRollRate ||
         f == Feature::kYawRate || f == Feature::kJoint2Rate;
}

Mirror::Mirror(const fw::StateSpace& space, const std::vector<double>& levels_deg)
    : space_(space), num_levels_(static_cast<int>(levels_deg.size())) {
  if (fw::NumStates(space) == 0) {
    throw std::invalid_argument("mirror: invalid state space");
  }
  for (int i = 0; i < space.num_dims; ++i) {
    const fw::StateDim& d = space.dim[i];
    if (MirrorNegates(d.feature) && !Symmetric(d)) {
      throw std::invalid_argument("mirror: state dimension " + std::to_string(i) +
                                  " is not symmetric about zero");
    }
  }
  for (int l = 0; l < num_levels_; ++l) {
    if (std::fabs(levels_deg[l] + levels_deg[num_levels_ - 1 - l]) > 1e-9) {
      throw std::invalid_argument("mirror: action levels are not symmetric about zero");
    }
  }
}

uint32_t Mirror::State(uint32_t index) const {
  // Row-major with dim 0 slowest (fw::StateIndex): peel the bins off from the last dim.
  uint16_t bins[fw::kMaxStateDims];
  for (int i = space_.num_dims - 1; i >= 0; --i) {
    bins[i] = static_cast<uint16_t>(index % space_.dim[i].bins);
    index /= space_.dim[i].bins;
  }
  uint32_t out = 0;
  for (int i = 0; i < space_.num_dims; ++i) {
    const fw::StateDim& d = space_.dim[i];
    out = out * d.bins + (MirrorNegates(d.feature) ? MirrorBin(d, bins[i]) : bins[i]);
  }
  return out;
}

uint16_t Mirror::Action(uint16_t action) const {
  // Servo 1 is the high digit (fw::ActionTarget); servo 2's level l becomes n - 1 - l.
  const int n = num_levels_;
  return static_cast<uint16_t>(action / n * n + (n - 1 - action % n));
}

std::vector<Step> Mirror::Episode(const std::vector<Step>& steps) const {
  std::vector<Step> out;
  out.reserve(steps.size());
  for (const Step& s : steps) {
    out.push_back({State(s.state), Action(s.action)});
  }
  return out;
}

}  // namespace felis::sim
