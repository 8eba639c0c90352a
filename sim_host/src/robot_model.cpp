// SPDX-License-Identifier: MIT
#include "felis/sim/robot_model.hpp"

namespace felis::sim {

Eigen::Matrix3d BoxInertia(double mass_kg, const Eigen::Vector3d& half_extents_m) {
  const Eigen::Vector3d s = 2.0 * half_extents_m;
  return (mass_kg / 12.0) * Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(),
                                            s.x() * s.x() + s.z() * s.z(),
                                            s.x() * s.x() + s.y() * s.y())
                                .asDiagonal();
}

double RobotModel::TotalMassKg() const {
  double m = 0;
  for (const auto& l : links) m += l.mass_kg;
  return m;
}

namespace {

// Hip box reaching sideways from the body's side, shin box hanging at the hip's outer end
// (sharing the hip's side face), for both sides; x_m is along the body towards its outer end.
void AddLegs(const RobotParams& p, Link link, double x_m, const std::string& prefix,
             std::vector<BoxPart>* boxes) {
  const double l = p.leg.box_long_m, s = p.leg.box_short_m;
  const double w = p.body.width_m, h = p.body.height_m;
  for (int side : {+1, -1}) {
    const std::string name = prefix + (side > 0 ? "_left" : "_right");
    boxes->push_back({name + "_hip",
                      link,
                      {x_m, side * (w / 2 + l / 2), 0.0},
                      {s / 2, l / 2, s / 2},
                      p.leg.box_mass_kg,
                      false});
    boxes->push_back({name + "_shin",
                      link,
                      {x_m, side * (w / 2 + l + s / 2), h / 2 - l / 2},
                      {s / 2, s / 2, l / 2},
                      p.leg.box_mass_kg,
                      true});
  }
}

LinkInertia ComputeLinkInertia(const std::vector<BoxPart>& boxes, Link link) {
  LinkInertia li{};
  li.com_m.setZero();
  for (const auto& b : boxes) {
    if (b.link != link) continue;
    li.mass_kg += b.mass_kg;
    li.com_m += b.mass_kg * b.centre_m;
  }
  li.com_m /= li.mass_kg;
  li.inertia_kg_m2.setZero();
  for (const auto& b : boxes) {
    if (b.link != link) continue;
    const Eigen::Vector3d r = b.centre_m - li.com_m;  // parallel axis theorem
    li.inertia_kg_m2 +=
        BoxInertia(b.mass_kg, b.half_extents_m) +
        b.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(li.inertia_kg_m2);
  li.principal_kg_m2 = eig.eigenvalues();
  li.principal_to_geom = eig.eigenvectors();
  // Keep the frame right-handed and as close to the geometric axes as possible: order the
  // eigenvectors by their dominant geometric axis and fix their signs.
  Eigen::Matrix3d ordered;
  Eigen::Vector3d moments;
  std::array<bool, 3> used{false, false, false};
  for (int axis = 0; axis < 3; ++axis) {
    int best = -1;
    for (int k = 0; k < 3; ++k) {
      if (!used[k] && (best < 0 || std::abs(li.principal_to_geom(axis, k)) >
                                       std::abs(li.principal_to_geom(axis, best)))) {
        best = k;
      }
    }
    used[best] = true;
    Eigen::Vector3d v = li.principal_to_geom.col(best);
    if (v(axis) < 0) v = -v;
    ordered.col(axis) = v;
    moments(axis) = li.principal_kg_m2(best);
  }
  li.principal_to_geom = ordered;
  li.principal_kg_m2 = moments;
  return li;
}

}  // namespace

RobotModel BuildRobotModel(const RobotParams& p) {
  RobotModel m;
  const Eigen::Vector3d body_half(p.body.length_m / 2, p.body.width_m / 2, p.body.height_m / 2);
  const auto& w = p.waist;
  const Eigen::Vector3d pivot1_in_front(w.servo1_pivot_in_front_x_m, 0.0,
                                        w.servo1_pivot_in_front_z_m);
  const Eigen::Vector3d servo2_from_servo1(w.servo2_from_servo1_x_m, w.servo2_from_servo1_y_m,
                                           w.servo2_from_servo1_z_m);
  const Eigen::Vector3d pivot2_in_rear(-w.rear_from_servo2_x_m, 0.0, 0.0);

  m.boxes.push_back({"front_body", Link::kFront, Eigen::Vector3d::Zero(), body_half,
                     p.body.front_mass_kg, false});
  AddLegs(p, Link::kFront, +p.leg.x_from_body_centre_m, "front", &m.boxes);
  const double b = w.bracket_size_m / 2;
  m.boxes.push_back({"waist_bracket",
                     Link::kBracket,
                     servo2_from_servo1 / 2,
                     {b, b, b},
                     w.bracket_mass_kg,
                     false});
  m.boxes.push_back(
      {"rear_body", Link::kRear, Eigen::Vector3d::Zero(), body_half, p.body.rear_mass_kg, false});
  AddLegs(p, Link::kRear, -p.leg.x_from_body_centre_m, "rear", &m.boxes);

  for (int i = 0; i < kLinkCount; ++i) m.links[i] = ComputeLinkInertia(m.boxes, Link(i));
  m.joints[0] = {Link::kFront, Link::kBracket, pivot1_in_front, Eigen::Vector3d::Zero(),
                 Eigen::Vector3d::UnitY()};
  m.joints[1] = {Link::kBracket, Link::kRear, servo2_from_servo1, pivot2_in_rear,
                 Eigen::Vector3d::UnitZ()};
  return m;
}

}  // namespace felis::sim
