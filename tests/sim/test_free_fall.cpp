// SPDX-License-Identifier: MIT
// Free flight: fall time, landing of the unlearned robot, conservation of angular momentum and
// the falling-cat effect, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "felis/sim/evaluation.hpp"
#include "felis/sim/open_loop.hpp"
#include "felis/sim/trace.hpp"

namespace felis::sim {
namespace {

// Bend and sweep through the action corners (Kane & Scher 1969: bend the spine, then swing the
// bend around the long axis): (u1, u2) = (+90,+90) (+90,-90) (-90,-90) (-90,+90) deg, repeated.
const std::vector<int> kSweep = {24, 20, 0, 4, 24, 20, 0, 4, 24};

TEST(FreeFall, FallTimeIsSqrtTwoHOverG) {
  RobotParams p = DefaultRobotParams();
  for (double h : {0.5, 1.0, 2.0}) {
    p.drop.height_m = h;
    const LandingReport r = RunOpenLoopDrop(p, {0.0, 0.0, 1}, {});
    ASSERT_TRUE(r.landed);
    const double expected = std::sqrt(2.0 * h / p.drop.gravity_m_s2);
    EXPECT_NEAR(r.fall_time_s, expected, 0.01 * expected) << "h = " << h;
  }
}

TEST(FreeFall, AFallThatNeverLandsScoresAsTheWorst) {
  RobotParams p = DefaultRobotParams();
  p.drop.height_m = 100.0;  // about 9 s of fall at g/4, beyond drop.max_fall_s = 5 s
  const LandingReport r = RunOpenLoopDrop(p, {0.0, 0.0, 1}, {});
  ASSERT_FALSE(r.landed);
  EXPECT_FALSE(r.on_feet);
  EXPECT_EQ(r.tilt_deg, 0.0);  // the empty report: what a summary must not count
  EXPECT_EQ(ScoredTiltDeg(r), kNotLandedTiltDeg);
  const LandingReport upright = RunOpenLoopDrop(DefaultRobotParams(), {0.0, 0.0, 1}, {});
  ASSERT_TRUE(upright.landed);
  EXPECT_EQ(ScoredTiltDeg(upright), upright.tilt_deg);
  // One landing and two that never landed: the median is the worst, not 0.
  EXPECT_EQ(Percentile({ScoredTiltDeg(upright), ScoredTiltDeg(r), ScoredTiltDeg(r)}, 0.5), 180.0);
}

TEST(FreeFall, UnlearnedRobotLandsOnItsBackOrSide) {
  const RobotParams p = DefaultRobotParams();
  const LandingReport back = RunOpenLoopDrop(p, {180.0, 0.0, 1}, {});
  ASSERT_TRUE(back.landed);
  EXPECT_FALSE(back.on_feet);
  EXPECT_GT(back.tilt_deg, 175.0);
  EXPECT_GT(std::abs(back.psi_deg), 175.0);
  const LandingReport side = RunOpenLoopDrop(p, {90.0, 0.0, 1}, {});
  ASSERT_TRUE(side.landed);
  EXPECT_FALSE(side.on_feet);
  EXPECT_NEAR(side.tilt_deg, 90.0, 3.0);
  EXPECT_NEAR(side.psi_deg, 90.0, 3.0);
  const LandingReport upright = RunOpenLoopDrop(p, {0.0, 0.0, 1}, {});
  EXPECT_TRUE(upright.on_feet);
  EXPECT_LT(upright.tilt_deg, 1.0);
}

// Bullet's multibody integrator is first order: the angular momentum it creates per step grows
// with dt^2 times the internal momentum exchange (largest where a servo reverses at its torque
// limit), accumulated over T/dt steps, so the drift over a fall scales with dt. Measured with this
// sweep (the most violent sequence the action set allows): 13 % of the front body's peak momentum
// at 1 ms, 6.4 % at 0.5 ms, 2.6 % at the default 0.2 ms, 1.3 % at 0.1 ms. Bound at the default
// step: 3.5 %. For scale: the robot's roll inertia is ~5e-5 kg m^2, so a drift of 3.5 % of the
// ~1e-3 kg m^2/s swing momentum would roll it by under 0.7 rad/s x the time left in the fall;
// the cross-engine test (MuJoCo RK4) checks the orientation this produces.
TEST(FreeFall, AngularMomentumDriftIsBoundedAndFirstOrder) {
  RobotParams p = DefaultRobotParams();
  const LandingReport r = RunOpenLoopDrop(p, {180.0, 0.0, 1}, kSweep);
  ASSERT_TRUE(r.landed);
  ASSERT_GT(r.peak_body_angmom_kg_m2_s, 1e-4);  // the sweep really moves the bodies
  EXPECT_LT(r.angmom_drift_kg_m2_s, 0.035 * r.peak_body_angmom_kg_m2_s);
  p.drop.physics_dt_s = 0.001;
  const double coarse = RunOpenLoopDrop(p, {180.0, 0.0, 1}, kSweep).angmom_drift_kg_m2_s;
  p.drop.physics_dt_s = 0.00025;
  const double fine = RunOpenLoopDrop(p, {180.0, 0.0, 1}, kSweep).angmom_drift_kg_m2_s;
  EXPECT_GT(coarse / fine, 2.0);  // 4x smaller step: first order gives ~4x, never less than 2x
  EXPECT_LT(coarse / fine, 8.0);
}

TEST(FreeFall, FallingCatEffectRollsWithZeroMomentum) {
  const RobotParams p = DefaultRobotParams();
  double max_l = 0;
  const LandingReport r = RunOpenLoopDrop(p, {180.0, 0.0, 1}, kSweep, [&](const Plant& plant) {
    if (plant.stage() == DropStage::kFalling) {
      max_l = std::max(max_l, plant.state().angmom_kg_m2_s.norm());
    }
  });
  ASSERT_TRUE(r.landed);
  // Started upside down at rest; the body rolled by tens of degrees with no external torque.
  const double rolled_deg = 180.0 - std::abs(r.psi_deg);
  EXPECT_GT(rolled_deg, 45.0);
  EXPECT_LT(max_l, 0.035 * r.peak_body_angmom_kg_m2_s);
  // Sweeping the other way rolls the other way.
  const LandingReport mirror =
      RunOpenLoopDrop(p, {180.0, 0.0, 1}, {24, 4, 0, 20, 24, 4, 0, 20, 24});
  EXPECT_LT(r.psi_deg * mirror.psi_deg, 0.0);
}

TEST(FreeFall, SameSeedSameTraceBitForBit) {
  const RobotParams p = DefaultRobotParams();
  auto trace = [&](uint64_t seed) {
    std::ostringstream out;
    RunOpenLoopDrop(p, {150.0, 5.0, seed}, kSweep,
                    [&](const Plant& plant) { WriteTraceRow(plant, out); });
    return out.str();
  };
  const std::string a = trace(7), b = trace(7), c = trace(8);
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // the seed drives the IMU noise and bias
}

TEST(FreeFall, BadActionIsRejectedBeforeFlying) {
  EXPECT_THROW(RunOpenLoopDrop(DefaultRobotParams(), {}, {3, 25}), std::invalid_argument);
  EXPECT_THROW(RunOpenLoopDrop(DefaultRobotParams(), {}, {-1}), std::invalid_argument);
}

}  // namespace
}  // namespace felis::sim
