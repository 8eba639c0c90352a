// SPDX-License-Identifier: MIT
// The one definition of posture angles used everywhere on the host (the firmware mirrors it).
//
// Front body attitude R (body -> world) = Rz(yaw) * Ry(-theta) * Rx(psi):
//   psi   = roll about the body's long x axis, (-180, 180] deg; 0 = feet down, 180 = upside down
//   theta = pitch of the long axis above the horizontal, [-90, 90] deg; positive = head up
// Hence theta = asin(R(2,0)) and psi = atan2(R(2,1), R(2,2)). (psi, theta) = (90, 0) lies on
// its side with the body's y axis (its left) pointing up.
#pragma once

#include <Eigen/Geometry>

namespace felis::sim {

struct PostureDeg {
  double psi_deg, theta_deg;
};

// Initial orientation (yaw 0) of a body from posture angles.
Eigen::Quaterniond OrientationFromPosture(double psi_deg, double theta_deg);

PostureDeg PostureFromOrientation(const Eigen::Matrix3d& body_to_world);

// Angle (deg) between the body's feet-down axis (-z) and world down.
double FeetDownAngleDeg(const Eigen::Matrix3d& body_to_world);

// The landing error: the larger of the two bodies' feet-down angles.
double TiltDeg(const Eigen::Matrix3d& front_to_world, const Eigen::Matrix3d& rear_to_world);

}  // namespace felis::sim
