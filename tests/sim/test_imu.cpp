// SPDX-License-Identifier: MIT
// The IMU measures specific force (gravity when held, ~zero in free fall, a spike at impact)
// and its gyro integrates to the true rotation.
#include <gtest/gtest.h>

#include <cmath>

#include "felis/sim/open_loop.hpp"

namespace felis::sim {
namespace {

Eigen::Vector3d AccelG(const Plant& plant) {
  const auto& a = plant.imu().accel;
  return Eigen::Vector3d(a[0], a[1], a[2]) / plant.params().imu.accel_lsb_per_g;
}

TEST(Imu, HeldReadsLocalGravityFallingReadsZeroImpactSpikes) {
  const RobotParams p = DefaultRobotParams();
  const double g_local = p.drop.gravity_m_s2 / kStandardGravityMS2;  // in g
  Eigen::Vector3d held_sum = Eigen::Vector3d::Zero(), fall_sum = Eigen::Vector3d::Zero();
  int held_n = 0, fall_n = 0;
  double fall_true_max = 0, impact_max = 0;
  RunOpenLoopDrop(p, {180.0, 0.0, 3}, {}, [&](const Plant& plant) {
    const double f_true = plant.true_specific_force_m_s2().norm();
    if (plant.stage() == DropStage::kHeld) {
      held_sum += AccelG(plant);
      ++held_n;
      EXPECT_NEAR(f_true, p.drop.gravity_m_s2, 1e-12);
    } else if (plant.stage() == DropStage::kFalling) {
      fall_sum += AccelG(plant);
      ++fall_n;
      fall_true_max = std::max(fall_true_max, f_true);
    } else {
      impact_max = std::max(impact_max, f_true);
    }
  });
  ASSERT_GT(held_n, 200);
  ASSERT_GT(fall_n, 800);
  const double bias_bound_g = std::sqrt(3.0) * p.imu.accel_bias_max_mg * 1e-3 + 0.002;
  // Upside down: the accelerometer's z axis points down, so it reads -g_local on z.
  const Eigen::Vector3d held = held_sum / held_n;
  EXPECT_NEAR(held.z(), -g_local, bias_bound_g);
  EXPECT_NEAR(held.norm(), g_local, bias_bound_g);
  // Free fall, unactuated: nothing but bias and noise.
  EXPECT_LT(fall_true_max, 1e-6);
  EXPECT_LT((fall_sum / fall_n).norm(), bias_bound_g);
  // The ground stops ~2.2 m/s within a few steps: tens of g_local.
  EXPECT_GT(impact_max, 10.0 * p.drop.gravity_m_s2);
}

TEST(Imu, GyroIntegratesToTheTrueRotation) {
  const RobotParams p = DefaultRobotParams();
  const std::vector<int> sweep = {24, 20, 0, 4, 24, 20, 0, 4, 24};
  Eigen::Quaterniond integrated = Eigen::Quaterniond::Identity(), start, end;
  Eigen::Vector3d last_rate = Eigen::Vector3d::Zero(), bias_dps = Eigen::Vector3d::Zero();
  bool started = false;
  const double dt = 1.0 / p.imu.rate_hz;
  RunOpenLoopDrop(p, {180.0, 0.0, 5}, sweep, [&](const Plant& plant) {
    if (!started) bias_dps = ImuModel(p.imu, 5).gyro_bias_dps();  // same seed, same unit
    const auto& g = plant.imu().gyro;
    const Eigen::Vector3d rate =
        (Eigen::Vector3d(g[0], g[1], g[2]) / p.imu.gyro_lsb_per_dps - bias_dps) * M_PI / 180.0;
    const PlantState s = plant.state();
    if (plant.stage() == DropStage::kFalling) {
      if (!started) {
        start = s.front_to_world;
        started = true;
      } else {
        const Eigen::Vector3d w = 0.5 * (rate + last_rate) * dt;  // trapezoid
        if (w.norm() > 0) integrated = integrated * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()));
      }
      end = s.front_to_world;
    }
    last_rate = rate;
  });
  const Eigen::Quaterniond truth = start.inverse() * end;
  const double rotated_deg = 2.0 * std::acos(std::min(1.0, std::abs(truth.w()))) * 180.0 / M_PI;
  const double error_deg =
      2.0 * std::acos(std::min(1.0, std::abs((truth.inverse() * integrated).w()))) * 180.0 / M_PI;
  EXPECT_GT(rotated_deg, 45.0);
  // Noise: 0.063 deg/s rms -> ~0.002 deg over the fall; quantization 0.06 deg/s per count;
  // sampling at 1 kHz of rates changing by ~500 rad/s^2: well under 1 deg.
  EXPECT_LT(error_deg, 1.0) << "rotated " << rotated_deg << " deg";
}

}  // namespace
}  // namespace felis::sim
