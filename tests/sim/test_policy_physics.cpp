// SPDX-License-Identifier: MIT
// The learned policies do not exploit Bullet: the joint trajectory the firmware produced in a
// Bullet landing, replayed in the independent MuJoCo (RK4) copy of the robot, ends with the same
// body attitude within the tolerance that Bullet's own momentum drift explains (3 deg, as in
// CrossEngine.BendAndSweepRollsTheBodyAndMujocoAgrees, whose drift accounts for ~2.2 deg).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <string>

#include "felis/sim/closed_loop.hpp"
#include "felis/sim/mujoco/replay.hpp"
#include "felis/sim/variation.hpp"

namespace felis::sim {
namespace {

struct Case {
  const char* policy;
  double psi0_deg, theta0_deg;
  bool ideal_imu;  // the paper-mode table is trained, and lands, with an ideal IMU
};

// gtest prints the case in test listings (and so in ctest's names): words, not its bytes.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.policy << " from (" << c.psi0_deg << ", " << c.theta0_deg << ") deg";
}

class PolicyPhysics : public ::testing::TestWithParam<Case> {};

TEST_P(PolicyPhysics, MujocoReplayOfTheFirmwaresJointsEndsAtTheSameAttitude) {
  const Case c = GetParam();
  const RobotParams p =
      c.ideal_imu ? WithoutSensorNoise(DefaultRobotParams()) : DefaultRobotParams();
  const Policy policy = LoadPolicy(c.policy, p);
  std::vector<JointSample> joints;
  PlantState first{}, last{};
  const Flight f = FlyClosedLoop(p, {c.psi0_deg, c.theta0_deg, 1}, policy,
                                 [&](const Plant& plant, const fw::TickOutputs&) {
                                   if (plant.stage() != DropStage::kFalling) return;
                                   const PlantState s = plant.state();
                                   if (joints.empty()) first = s;
                                   last = s;
                                   joints.push_back({s.time_s, s.joint_rad, s.joint_rad_s});
                                 });
  ASSERT_TRUE(f.landing.landed);
  EXPECT_TRUE(f.landing.on_feet) << "the replayed flight should be a landing on its feet";
  ASSERT_GT(joints.size(), 500u);
  // The policy really moved the waist (otherwise the comparison would be trivial).
  double max_joint_deg = 0;
  for (const auto& j : joints) {
    max_joint_deg = std::max({max_joint_deg, std::fabs(j.joint_rad[0]), std::fabs(j.joint_rad[1])});
  }
  max_joint_deg *= 180.0 / M_PI;
  EXPECT_GT(max_joint_deg, 30.0);
  const ReplayResult mj = MujocoReplay(p, first.front_to_world, joints);
  const double front_deg = mj.front_to_world.angularDistance(last.front_to_world) * 180.0 / M_PI;
  const double rear_deg = mj.rear_to_world.angularDistance(last.rear_to_world) * 180.0 / M_PI;
  const double turned_deg =
      first.front_to_world.angularDistance(last.front_to_world) * 180.0 / M_PI;
  std::printf(
      "%s from (%.0f, %.0f): front turned %.1f deg in Bullet; MuJoCo differs by %.2f "
      "(front) %.2f (rear) deg\n",
      c.policy, c.psi0_deg, c.theta0_deg, turned_deg, front_deg, rear_deg);
  EXPECT_LT(mj.max_tracking_error_rad * 180.0 / M_PI, 0.1);
  EXPECT_LT(front_deg, 3.0);
  EXPECT_LT(rear_deg, 3.0);
}

INSTANTIATE_TEST_SUITE_P(CommittedPolicies, PolicyPhysics,
                         ::testing::Values(Case{"paper", 180.0, 0.0, true},
                                           Case{"extended", 180.0, 0.0, false},
                                           Case{"extended", -90.0, 0.0, false}),
                         // "extended_from_minus90" rather than the bytes of the struct.
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           const int psi0 = static_cast<int>(param_info.param.psi0_deg);
                           return std::string(param_info.param.policy) + "_from_" +
                                  (psi0 < 0 ? "minus" : "") + std::to_string(std::abs(psi0));
                         });

}  // namespace
}  // namespace felis::sim
