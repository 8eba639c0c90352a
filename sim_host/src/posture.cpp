// SPDX-License-Identifier: MIT
#include "felis/sim/posture.hpp"

#include <algorithm>
#include <cmath>

namespace felis::sim {
namespace {
constexpr double kDegPerRad = 180.0 / M_PI;
}

Eigen::Quaterniond OrientationFromPosture(double psi_deg, double theta_deg) {
  const Eigen::AngleAxisd pitch(-theta_deg / kDegPerRad, Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd roll(psi_deg / kDegPerRad, Eigen::Vector3d::UnitX());
  return Eigen::Quaterniond(pitch * roll).normalized();
}

PostureDeg PostureFromOrientation(const Eigen::Matrix3d& r) {
  const double s = std::clamp(r(2, 0), -1.0, 1.0);
  return {std::atan2(r(2, 1), r(2, 2)) * kDegPerRad, std::asin(s) * kDegPerRad};
}

double FeetDownAngleDeg(const Eigen::Matrix3d& r) {
  // Body -z in world is -r.col(2); its angle to world -z has cosine r(2,2).
  return std::acos(std::clamp(r(2, 2), -1.0, 1.0)) * kDegPerRad;
}

double TiltDeg(const Eigen::Matrix3d& front, const Eigen::Matrix3d& rear) {
  return std::max(FeetDownAngleDeg(front), FeetDownAngleDeg(rear));
}

}  // namespace felis::sim
