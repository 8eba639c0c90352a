// SPDX-License-Identifier: MIT
// MJCF generation from the engine-independent RobotModel (never from hand-copied numbers).
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "felis/sim/mujoco/robot.hpp"

namespace felis::sim {
namespace {

const char* BodyName(Link link) {
  switch (link) {
    case Link::kFront:
      return "front";
    case Link::kBracket:
      return "bracket";
    case Link::kRear:
      return "rear";
  }
  return "?";
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(17) << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

void Geoms(const RobotModel& model, Link link, const std::string& indent, std::ostream& out) {
  for (const BoxPart& box : model.boxes) {
    if (box.link != link) continue;
    out << indent << "<geom name=\"" << box.name << "\" type=\"box\" pos=\"" << Vec(box.centre_m)
        << "\" size=\"" << Vec(box.half_extents_m) << "\" mass=\"" << box.mass_kg
        << "\" contype=\"0\" conaffinity=\"0\"/>\n";
  }
}

// A child body hangs on joint j: at the zero angle all geometric frames are parallel, so the
// child's frame sits at pivot_in_parent - pivot_in_child in the parent's frame, and the hinge
// passes through pivot_in_child along the axis (child frame), as in the Bullet plant.
void OpenChild(const RobotModel& model, int j, const std::string& indent, std::ostream& out) {
  const RobotModel::Joint& joint = model.joints[j];
  out << indent << "<body name=\"" << BodyName(joint.child) << "\" pos=\""
      << Vec(joint.pivot_in_parent_m - joint.pivot_in_child_m) << "\">\n";
  out << indent << "  <joint name=\"servo" << j + 1 << "\" type=\"hinge\" pos=\""
      << Vec(joint.pivot_in_child_m) << "\" axis=\"" << Vec(joint.axis)
      << "\" limited=\"false\" damping=\"0\" armature=\"0\" frictionloss=\"0\"/>\n";
  Geoms(model, joint.child, indent + "  ", out);
}

}  // namespace

std::string RobotMjcf(const RobotParams& params, const RobotModel& model, double timestep_s) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "<mujoco model=\"felis\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n"
      << "  <option timestep=\"" << timestep_s << "\" gravity=\"0 0 " << -params.drop.gravity_m_s2
      << "\" integrator=\"RK4\" density=\"0\" viscosity=\"0\">\n"
      << "    <flag contact=\"disable\"/>\n"
      << "  </option>\n"
      << "  <worldbody>\n"
      << "    <body name=\"front\" pos=\"0 0 0\">\n"
      << "      <freejoint name=\"float\"/>\n";
  Geoms(model, Link::kFront, "      ", out);
  if (model.joints[0].parent != Link::kFront || model.joints[1].parent != model.joints[0].child) {
    throw std::runtime_error("RobotMjcf: expected a chain front -> servo1 -> servo2");
  }
  OpenChild(model, 0, "      ", out);
  OpenChild(model, 1, "        ", out);
  out << "        </body>\n"
      << "      </body>\n"
      << "    </body>\n"
      << "  </worldbody>\n"
      << "</mujoco>\n";
  return out.str();
}

}  // namespace felis::sim
