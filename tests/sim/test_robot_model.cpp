// SPDX-License-Identifier: MIT
// The assembled Bullet model against an independent computation from the box list.
#include <gtest/gtest.h>

#include <cmath>

#include "felis/sim/plant.hpp"
#include "felis/sim/posture.hpp"

namespace felis::sim {
namespace {

struct ZeroPoseBox {
  double mass_kg;
  Eigen::Vector3d centre_m, size_m;  // front geometric frame, zero joint angles
};

// Box positions at the zero pose straight from the parameters (not from BuildRobotModel).
std::vector<ZeroPoseBox> PaperBoxes(const RobotParams& p) {
  const auto& w = p.waist;
  const Eigen::Vector3d pivot1(w.servo1_pivot_in_front_x_m, 0, w.servo1_pivot_in_front_z_m);
  const Eigen::Vector3d s12(w.servo2_from_servo1_x_m, w.servo2_from_servo1_y_m,
                            w.servo2_from_servo1_z_m);
  const Eigen::Vector3d rear = pivot1 + s12 + Eigen::Vector3d(w.rear_from_servo2_x_m, 0, 0);
  const Eigen::Vector3d body(p.body.length_m, p.body.width_m, p.body.height_m);
  std::vector<ZeroPoseBox> boxes = {{p.body.front_mass_kg, Eigen::Vector3d::Zero(), body},
                                    {p.body.rear_mass_kg, rear, body},
                                    {w.bracket_mass_kg, pivot1 + s12 / 2,
                                     Eigen::Vector3d::Constant(w.bracket_size_m)}};
  const double l = p.leg.box_long_m, s = p.leg.box_short_m, bw = p.body.width_m;
  for (const Eigen::Vector3d& centre : {Eigen::Vector3d(Eigen::Vector3d::Zero()), rear}) {
    const double x = centre.x() + (centre.x() == 0 ? 1 : -1) * p.leg.x_from_body_centre_m;
    for (double side : {1.0, -1.0}) {
      boxes.push_back({p.leg.box_mass_kg, {x, centre.y() + side * (bw / 2 + l / 2), 0}, {s, l, s}});
      boxes.push_back({p.leg.box_mass_kg,
                       {x, centre.y() + side * (bw / 2 + l + s / 2), p.body.height_m / 2 - l / 2},
                       {s, s, l}});
    }
  }
  return boxes;
}

TEST(RobotModel, PaperMassesAndEnvelope) {
  const RobotParams p = DefaultRobotParams();
  const RobotModel m = BuildRobotModel(p);
  EXPECT_NEAR(m.TotalMassKg(), 0.280, 1e-12);
  int paper_boxes = 0, feet = 0;
  for (const auto& b : m.boxes) {
    if (b.name != "waist_bracket") ++paper_boxes;
    if (b.is_foot) ++feet;
  }
  EXPECT_EQ(paper_boxes, 10);
  EXPECT_EQ(feet, 4);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& b : PaperBoxes(p)) {
    lo = lo.cwiseMin(b.centre_m - b.size_m / 2);
    hi = hi.cwiseMax(b.centre_m + b.size_m / 2);
  }
  const Eigen::Vector3d extent = hi - lo;
  EXPECT_NEAR(extent.x(), 0.19, 0.005);  // paper: about 19 cm long
  EXPECT_NEAR(extent.y(), 0.07, 0.005);  // paper: about 7 cm wide (the 3 mm servo offset adds)
  EXPECT_LE(extent.z(), 0.04 + 1e-9);    // paper: about 4 cm high
}

TEST(RobotModel, BulletMassComAndInertiaMatchTheBoxList) {
  const RobotParams p = DefaultRobotParams();
  for (const auto& [psi, theta] : {std::pair{0.0, 0.0}, {180.0, 0.0}, {63.0, -12.0}}) {
    Plant plant(p, {psi, theta, 1});
    const Eigen::Matrix3d r = OrientationFromPosture(psi, theta).toRotationMatrix();
    // Independent: parallel-axis sum over the boxes in the front body frame, then rotated.
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    for (const auto& b : PaperBoxes(p)) {
      mass += b.mass_kg;
      com += b.mass_kg * b.centre_m;
    }
    com /= mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (const auto& b : PaperBoxes(p)) {
      const Eigen::Vector3d s2 = b.size_m.cwiseProduct(b.size_m);
      inertia += (b.mass_kg / 12.0) *
                 Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal();
      const Eigen::Vector3d d = b.centre_m - com;
      inertia += b.mass_kg * (d.dot(d) * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    EXPECT_NEAR(plant.BulletTotalMassKg(), 0.280, 1e-12);
    const Eigen::Matrix3d expected = r * inertia * r.transpose();
    const Eigen::Matrix3d got = plant.BulletInertiaAboutComWorld();
    EXPECT_LT((got - expected).norm(), 1e-9 * expected.norm() + 1e-12)
        << "psi " << psi << "\nexpected\n" << expected << "\ngot\n" << got;
    // COM and placement together: with the independent COM, the lowest box corner must sit
    // exactly at the drop height.
    const Eigen::Vector3d com_world = plant.BulletComWorldM();
    double lowest = 1e9;
    for (const auto& b : PaperBoxes(p)) {
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d k(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5);
        lowest = std::min(lowest, (com_world + r * (b.centre_m + k.cwiseProduct(b.size_m) - com)).z());
      }
    }
    EXPECT_NEAR(lowest, p.drop.height_m, 1e-12) << "psi " << psi;
  }
}

TEST(RobotModel, AsymmetricWaist) {
  // Two real servos in series, not an ideal universal joint: the rear body is offset sideways
  // and the axes do not intersect, so the model has no left-right mirror symmetry.
  const RobotModel m = BuildRobotModel(DefaultRobotParams());
  const Eigen::Vector3d s12 = m.joints[1].pivot_in_parent_m;
  EXPECT_GT(std::abs(s12.y()), 1e-3);
  EXPECT_GT(std::abs(s12.z()), 1e-3);
  EXPECT_EQ(m.joints[0].axis, Eigen::Vector3d::UnitY());  // u1: front body about its y
  EXPECT_EQ(m.joints[1].axis, Eigen::Vector3d::UnitZ());  // u2: rear body about its z
}

}  // namespace
}  // namespace felis::sim
