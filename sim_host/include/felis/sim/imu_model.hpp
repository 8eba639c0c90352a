// SPDX-License-Identifier: MIT
// A 6-axis MEMS IMU (TDK InvenSense ICM-42688-P class, config/robot.json "imu"): turns the true
// body rate and specific force at its mounting point into 16-bit raw counts with a per-unit bias
// (drawn once from the seed), white noise from the datasheet noise densities, rounding and
// saturation at the full-scale range.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>

#include "felis/sim/robot_params.hpp"

namespace felis::sim {

inline constexpr double kStandardGravityMS2 = 9.80665;  // the unit "g" of the accelerometer

struct ImuRaw {
  std::array<int16_t, 3> gyro;   // 1 / gyro_lsb_per_dps deg/s per count, IMU (= front body) axes
  std::array<int16_t, 3> accel;  // 1 / accel_lsb_per_g g per count
};

class ImuModel {
 public:
  ImuModel(const ImuParams& params, uint64_t seed);

  // rate_rad_s: body angular velocity; specific_force_m_s2: (a - g) in body axes.
  ImuRaw Sample(const Eigen::Vector3d& rate_rad_s, const Eigen::Vector3d& specific_force_m_s2);

  const Eigen::Vector3d& gyro_bias_dps() const { return gyro_bias_dps_; }
  const Eigen::Vector3d& accel_bias_g() const { return accel_bias_g_; }
  double gyro_sigma_dps() const { return gyro_sigma_dps_; }
  double accel_sigma_g() const { return accel_sigma_g_; }

 private:
  ImuParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  Eigen::Vector3d gyro_bias_dps_, accel_bias_g_;
  double gyro_sigma_dps_, accel_sigma_g_;
};

}  // namespace felis::sim
