// SPDX-License-Identifier: MIT
// The robot as a list of boxes on three links, and the mass properties that follow from it.
// Engine-independent: the Bullet plant and the MuJoCo copy are both built from this.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "felis/sim/robot_params.hpp"

namespace felis::sim {

// Link indices: the front body is the floating base, the bracket hangs on servo 1, the rear
// body on servo 2.
enum class Link : int { kFront = 0, kBracket = 1, kRear = 2 };
inline constexpr int kLinkCount = 3;

// One rigid box. Geometric link frames: front and rear at their body box centres with the
// body axes (x rear->head, y left, z up), the bracket at servo 1's pivot. At zero joint angles
// all three frames are parallel.
struct BoxPart {
  std::string name;
  Link link;
  Eigen::Vector3d centre_m;        // in the link's geometric frame
  Eigen::Vector3d half_extents_m;  // along the link's geometric axes
  double mass_kg;
  bool is_foot;  // a shin box: first contact by one of these is a landing on the feet
};

struct LinkInertia {
  double mass_kg;
  Eigen::Vector3d com_m;              // in the geometric frame
  Eigen::Matrix3d inertia_kg_m2;      // about the COM, geometric axes
  Eigen::Matrix3d principal_to_geom;  // columns: principal axes in geometric coordinates
  Eigen::Vector3d principal_kg_m2;    // principal moments, matching the columns above
};

struct RobotModel {
  std::vector<BoxPart> boxes;
  std::array<LinkInertia, kLinkCount> links;
  // Joint i (0 = servo 1, 1 = servo 2): pivot in parent and child geometric frames, axis in
  // the child geometric frame (equal to the parent's at zero angle).
  struct Joint {
    Link parent, child;
    Eigen::Vector3d pivot_in_parent_m, pivot_in_child_m, axis;
  };
  std::array<Joint, 2> joints;

  double TotalMassKg() const;
};

RobotModel BuildRobotModel(const RobotParams& params);

// Box inertia about its own centre, box axes: m/12 (b^2 + c^2) ...
Eigen::Matrix3d BoxInertia(double mass_kg, const Eigen::Vector3d& half_extents_m);

}  // namespace felis::sim
