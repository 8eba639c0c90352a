// SPDX-License-Identifier: MIT
// Cross-engine checks: the Bullet plant against an independent MuJoCo (RK4) copy built from the
// same RobotModel. The falling-cat effect must be physics, not an artefact of one integrator.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "felis/sim/mujoco/replay.hpp"
#include "felis/sim/open_loop.hpp"
#include "felis/sim/posture.hpp"

namespace felis::sim {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
// Kane and Scher's bend-and-sweep, as action indices (servo 1 level * 5 + servo 2 level):
// bend the waist to +90 deg, sweep servo 2 through -90 .. +90 while servo 1 goes round
// (+90, -90), repeated twice, ending bent again.
const std::vector<int> kBendAndSweep = {24, 20, 0, 4, 24, 20, 0, 4, 24};

double AngleBetweenDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * kDegPerRad;
}

// One Bullet flight, sampled every IMU period from release to the last instant before contact.
struct BulletFlight {
  std::vector<JointSample> joints;
  std::vector<PlantState> states;
  std::vector<Eigen::Matrix3d> inertia_world;  // about the COM, as Bullet holds it
  LandingReport landing;
};

BulletFlight FlyBullet(const RobotParams& p, const DropSetup& setup,
                       const std::vector<int>& actions) {
  BulletFlight f;
  f.landing = RunOpenLoopDrop(p, setup, actions, [&f](const Plant& plant) {
    if (plant.stage() != DropStage::kFalling) return;
    const PlantState s = plant.state();
    f.joints.push_back({s.time_s, s.joint_rad, s.joint_rad_s});
    f.states.push_back(s);
    f.inertia_world.push_back(plant.BulletInertiaAboutComWorld());
  });
  return f;
}

// The box list at the zero pose, in the front body's geometric frame, summed independently of
// both engines (box inertia about its centre plus the parallel-axis term).
struct MassProperties {
  double mass_kg = 0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();
};

MassProperties BoxListAtZeroPose(const RobotModel& m) {
  std::array<Eigen::Vector3d, kLinkCount> origin;  // link frame origins in the front frame
  origin[0].setZero();
  for (const auto& j : m.joints) {
    origin[static_cast<int>(j.child)] =
        origin[static_cast<int>(j.parent)] + j.pivot_in_parent_m - j.pivot_in_child_m;
  }
  MassProperties mp;
  for (const BoxPart& b : m.boxes) {
    mp.mass_kg += b.mass_kg;
    mp.com_m += b.mass_kg * (origin[static_cast<int>(b.link)] + b.centre_m);
  }
  mp.com_m /= mp.mass_kg;
  for (const BoxPart& b : m.boxes) {
    const Eigen::Vector3d s = 2.0 * b.half_extents_m, s2 = s.cwiseProduct(s);
    const Eigen::Vector3d r = origin[static_cast<int>(b.link)] + b.centre_m - mp.com_m;
    mp.inertia_kg_m2 +=
        (b.mass_kg / 12.0) * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y())
                                 .asDiagonal()
                                 .toDenseMatrix() +
        b.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  return mp;
}

// Relative agreement of two inertia tensors (Frobenius norm of the difference / of the first).
double RelativeDifference(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / a.norm();
}

TEST(MujocoModel, MassComAndInertiaMatchBulletAndTheBoxList) {
  const RobotParams p = DefaultRobotParams();
  const MassProperties boxes = BoxListAtZeroPose(BuildRobotModel(p));
  EXPECT_NEAR(boxes.mass_kg, 0.280, 1e-12);  // the paper's robot
  MujocoRobot mj(p);
  for (const auto& [psi, theta] : {std::pair{0.0, 0.0}, {180.0, 0.0}, {63.0, -12.0}}) {
    SCOPED_TRACE("psi0 " + std::to_string(psi) + " theta0 " + std::to_string(theta));
    const Eigen::Quaterniond q = OrientationFromPosture(psi, theta);
    const Eigen::Matrix3d r = q.toRotationMatrix();
    mj.SetRestPose(Eigen::Vector3d::Zero(), q, {0.0, 0.0});
    EXPECT_NEAR(mj.TotalMassKg(), boxes.mass_kg, 1e-12);
    // COM in the front frame to 1 um; inertia to 1e-9 relative (both are exact sums).
    const Eigen::Vector3d com_in_front = r.transpose() * (mj.ComWorldM() - mj.front_origin_m());
    EXPECT_LT((com_in_front - boxes.com_m).norm(), 1e-6);
    EXPECT_LT(
        RelativeDifference(r * boxes.inertia_kg_m2 * r.transpose(), mj.InertiaAboutComWorld()),
        1e-9);

    // Bullet places the lowest box corner at drop.height_m: place MuJoCo by its own geoms the
    // same way, then both engines must put the COM at the same world point.
    Plant bullet(p, {psi, theta, 1});
    EXPECT_NEAR(bullet.BulletTotalMassKg(), mj.TotalMassKg(), 1e-12);
    const Eigen::Vector3d lift(0, 0, p.drop.height_m - mj.LowestPointZM());
    EXPECT_LT((bullet.BulletComWorldM() - (mj.ComWorldM() + lift)).norm(), 1e-6);
    EXPECT_LT(RelativeDifference(bullet.BulletInertiaAboutComWorld(), mj.InertiaAboutComWorld()),
              1e-9);
  }
}

// Gravity, step and integrator come from the parameters: released at rest with the hinges free,
// the COM falls g t^2 / 2 (RK4 is exact for it) and nothing turns.
TEST(MujocoModel, OptionsFromTheParameters) {
  RobotParams p = DefaultRobotParams();
  p.drop.gravity_m_s2 = 3.7;
  MujocoOptions options;
  options.timestep_s = 2.5e-4;
  MujocoRobot mj(p, options);
  EXPECT_EQ(mj.model()->opt.integrator, mjINT_RK4);
  EXPECT_DOUBLE_EQ(mj.timestep_s(), 2.5e-4);
  const Eigen::Quaterniond q0 = OrientationFromPosture(30.0, 20.0);
  mj.SetRestPose(Eigen::Vector3d(0, 0, 2), q0, {0.4, -0.3});
  const Eigen::Vector3d com0 = mj.ComWorldM();
  for (int n = 0; n < 400; ++n) mj.Step();
  const double t = mj.time_s();
  EXPECT_NEAR(t, 0.1, 1e-12);
  EXPECT_LT((mj.ComWorldM() - (com0 - Eigen::Vector3d(0, 0, 3.7 * t * t / 2))).norm(), 1e-9);
  EXPECT_LT(AngleBetweenDeg(mj.front_to_world(), q0), 1e-6);
  EXPECT_NEAR(mj.joint_rad()[0], 0.4, 1e-9);
  EXPECT_NEAR(mj.joint_rad()[1], -0.3, 1e-9);
  EXPECT_THROW(MujocoRobot(p, {2.5e-4, 4000.0}), std::invalid_argument);  // tracking too stiff
}

// Kinematics along a real flight: MuJoCo posed with Bullet's front attitude and joint angles
// must put the rear body where Bullet has it, and hold the same inertia about the COM. This
// pins the hinge sign (Bullet's child frame turns by +q about the axis, as MuJoCo's hinge) and
// the pivots in bent poses, not just at zero.
TEST(MujocoModel, HingeSignAndPivotsMatchBulletInBentPoses) {
  const RobotParams p = DefaultRobotParams();
  const BulletFlight f = FlyBullet(p, {180.0, 0.0, 1}, kBendAndSweep);
  ASSERT_GT(f.states.size(), 100u);
  MujocoRobot mj(p);
  double max_joint_deg = 0, worst_rear_deg = 0, worst_inertia = 0;
  for (size_t k = 0; k < f.states.size(); k += 10) {
    const PlantState& s = f.states[k];
    mj.SetRestPose(Eigen::Vector3d::Zero(), s.front_to_world, s.joint_rad);
    for (double q : s.joint_rad) max_joint_deg = std::max(max_joint_deg, std::fabs(q) * kDegPerRad);
    worst_rear_deg = std::max(worst_rear_deg, AngleBetweenDeg(mj.rear_to_world(), s.rear_to_world));
    worst_inertia =
        std::max(worst_inertia, RelativeDifference(f.inertia_world[k], mj.InertiaAboutComWorld()));
  }
  EXPECT_GT(max_joint_deg, 60.0);  // the flight did bend the waist
  EXPECT_LT(worst_rear_deg, 1e-6);
  EXPECT_LT(worst_inertia, 1e-9);
}

// The bend-and-sweep flight from upside down at the default parameters, flown once.
const BulletFlight& DefaultFlight() {
  static const BulletFlight flight =
      FlyBullet(DefaultRobotParams(), {180.0, 0.0, 1}, kBendAndSweep);
  return flight;
}

// The falling-cat effect in Bullet, and the same joint trajectory flown by MuJoCo.
//
// Tolerance, 3 deg for each body's attitude at the end of the flight: the engines integrate the
// same rigid-body model, so they differ by integration error only. MuJoCo (RK4, computed-torque
// joint tracking) keeps L to ~1e-9 of the peak body momentum and follows the joints to < 0.1 deg.
// Bullet's multibody step gains angular momentum dL (asserted below 5 % of the peak body
// momentum; 2.6 % measured at the default 0.2 ms step, 2.6e-5 kg m^2/s). A dL turns the whole
// robot at I_sys^-1 dL, I_sys's smallest moment being 5e-5 kg m^2 (straight) to 1.7e-4 (bent),
// about the long axis; Bullet's dL(t) integrated that way over its flight is 2.1 deg, and the
// next test shows it accounts for the whole difference (2.2 deg). 3 deg is that plus margin for
// the drift's run-to-run and step-to-step variation; a wrong hinge sign, pivot, mass or inertia
// moves the end attitude by tens of degrees (the whole effect is 90 deg).
TEST(CrossEngine, BendAndSweepRollsTheBodyAndMujocoAgrees) {
  const RobotParams p = DefaultRobotParams();
  const BulletFlight& f = DefaultFlight();
  ASSERT_TRUE(f.landing.landed);
  ASSERT_GT(f.states.size(), 500u);
  const PlantState &first = f.states.front(), &last = f.states.back();

  // Bullet: a large roll about the long axis with (nearly) zero angular momentum.
  const double psi_end = PostureFromOrientation(last.front_to_world.toRotationMatrix()).psi_deg;
  const double roll_deg = std::remainder(psi_end - 180.0, 360.0);
  EXPECT_GT(std::fabs(roll_deg), 45.0);  // docs/design.md, "What the physics allows": ~100 deg per 0.4 s sweep; two sweeps
  double bullet_drift = 0, bullet_peak_front = 0;
  for (const PlantState& s : f.states) {
    bullet_drift = std::max(bullet_drift, (s.angmom_kg_m2_s - first.angmom_kg_m2_s).norm());
    bullet_peak_front = std::max(bullet_peak_front, s.front_angmom_kg_m2_s.norm());
  }
  EXPECT_LT(bullet_drift, 0.05 * bullet_peak_front);

  // MuJoCo: the same joint trajectory from the same start.
  const ReplayResult mj = MujocoReplay(p, first.front_to_world, f.joints);
  EXPECT_NEAR(mj.end_time_s, last.time_s, 1e-9);
  EXPECT_LT(mj.max_tracking_error_rad * kDegPerRad, 0.1);
  EXPECT_LT(mj.angmom_drift_kg_m2_s, 1e-6 * mj.peak_front_angmom_kg_m2_s);
  // The same motion exchanges the same momentum between the bodies.
  EXPECT_NEAR(mj.peak_front_angmom_kg_m2_s, bullet_peak_front, 0.05 * bullet_peak_front);
  const double front_diff = AngleBetweenDeg(mj.front_to_world, last.front_to_world);
  const double rear_diff = AngleBetweenDeg(mj.rear_to_world, last.rear_to_world);
  const double mj_psi = PostureFromOrientation(mj.front_to_world.toRotationMatrix()).psi_deg;
  std::printf(
      "bend-and-sweep: flight %.3f s, Bullet roll %.2f deg (psi %.2f, MuJoCo %.2f); attitude "
      "difference front %.3f rear %.3f deg; L drift Bullet %.3g (%.2g of peak body %.3g), "
      "MuJoCo %.3g (%.2g) kg m^2/s; MuJoCo tracking %.4f deg\n",
      last.time_s - first.time_s, roll_deg, psi_end, mj_psi, front_diff, rear_diff, bullet_drift,
      bullet_drift / bullet_peak_front, bullet_peak_front, mj.angmom_drift_kg_m2_s,
      mj.angmom_drift_kg_m2_s / mj.peak_front_angmom_kg_m2_s,
      mj.max_tracking_error_rad * kDegPerRad);
  EXPECT_LT(front_diff, 3.0);
  EXPECT_LT(rear_diff, 3.0);

  // MuJoCo's answer is converged in its own step: 2.5x coarser moves it by < 0.05 deg.
  MujocoOptions coarse;
  coarse.timestep_s = 2.5 * p.drop.physics_dt_s;
  const ReplayResult mj_coarse = MujocoReplay(p, first.front_to_world, f.joints, coarse);
  EXPECT_LT(AngleBetweenDeg(mj_coarse.front_to_world, mj.front_to_world), 0.05);
}

// What is left between the engines is Bullet's angular momentum drift. With the joint path
// fixed, the attitude obeys the reconstruction equation omega = I_sys^-1 (L - A(shape) shape_dot)
// (Montgomery, "Gauge theory of the falling cat", 1993): a momentum error dL(t) adds
// I_sys(t)^-1 dL(t) to the whole robot's rate, the same for both bodies. Integrated over Bullet's
// own flight (I_sys and L as Bullet reports them) it predicts the rotation from MuJoCo's attitude
// to Bullet's, to first order. Residual bound 0.25 deg: the joint tracking error (< 0.1 deg) plus
// the second-order term (~(2 deg)^2 in radians, 0.07 deg), with margin.
// Returns the size (deg) of the drift-predicted rotation.
double ExpectDifferenceIsDrift(const BulletFlight& f) {
  EXPECT_GT(f.states.size(), 500u);
  const PlantState &first = f.states.front(), &last = f.states.back();
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();  // rotation vector, world axes, rad
  for (size_t k = 1; k < f.states.size(); ++k) {
    const double dt = f.states[k].time_s - f.states[k - 1].time_s;
    const Eigen::Vector3d dl = f.states[k].angmom_kg_m2_s - first.angmom_kg_m2_s;
    predicted += dt * f.inertia_world[k].ldlt().solve(dl);
  }
  const ReplayResult mj = MujocoReplay(DefaultRobotParams(), first.front_to_world, f.joints);
  auto observed = [](const Eigen::Quaterniond& bullet, const Eigen::Quaterniond& mujoco) {
    const Eigen::AngleAxisd r(bullet * mujoco.inverse());  // world-frame rotation mj -> Bullet
    return Eigen::Vector3d(r.angle() * r.axis());
  };
  const Eigen::Vector3d front = observed(last.front_to_world, mj.front_to_world);
  const Eigen::Vector3d rear = observed(last.rear_to_world, mj.rear_to_world);
  std::printf(
      "drift-predicted rotation (%.3f, %.3f, %.3f) deg; observed front (%.3f, %.3f, %.3f)"
      " rear (%.3f, %.3f, %.3f) deg\n",
      predicted.x() * kDegPerRad, predicted.y() * kDegPerRad, predicted.z() * kDegPerRad,
      front.x() * kDegPerRad, front.y() * kDegPerRad, front.z() * kDegPerRad, rear.x() * kDegPerRad,
      rear.y() * kDegPerRad, rear.z() * kDegPerRad);
  EXPECT_LT((front - predicted).norm() * kDegPerRad, 0.25);
  EXPECT_LT((rear - predicted).norm() * kDegPerRad, 0.25);
  return predicted.norm() * kDegPerRad;
}

TEST(CrossEngine, AttitudeDifferenceIsBulletsMomentumDrift) {
  // At the default step there is a drift to explain (the 2.2 deg of the test above).
  EXPECT_GT(ExpectDifferenceIsDrift(DefaultFlight()), 1.0);
}

// The same on another flight, so the agreement is not one trajectory's coincidence: from on its
// side, pitched, with an irregular sequence through all four corners and the centre.
TEST(CrossEngine, AttitudeDifferenceIsBulletsMomentumDriftOnAnotherFlight) {
  const BulletFlight f =
      FlyBullet(DefaultRobotParams(), {60.0, -10.0, 2}, {4, 20, 24, 0, 12, 3, 21, 9});
  ASSERT_TRUE(f.landing.landed);
  const double turned_deg =
      AngleBetweenDeg(f.states.front().front_to_world, f.states.back().front_to_world);
  std::printf("second flight: front body turned %.1f deg\n", turned_deg);
  EXPECT_GT(turned_deg, 20.0);  // a real reorientation, not a still robot
  ExpectDifferenceIsDrift(f);
}

}  // namespace
}  // namespace felis::sim
