// SPDX-License-Identifier: MIT
#include "felis/sim/imu_model.hpp"

#include <algorithm>
#include <cmath>

namespace felis::sim {
namespace {

int16_t ToCounts(double value) {
  return static_cast<int16_t>(std::clamp(std::round(value), -32768.0, 32767.0));
}

}  // namespace

ImuModel::ImuModel(const ImuParams& params, uint64_t seed)
    : params_(params),
      rng_(seed ^ 0x1e4d'42688ull),  // IMU stream independent of other users of the seed
      gyro_sigma_dps_(params.gyro_noise_dps_rthz * std::sqrt(params.noise_bandwidth_hz)),
      accel_sigma_g_(params.accel_noise_ug_rthz * 1e-6 * std::sqrt(params.noise_bandwidth_hz)) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 3; ++i) gyro_bias_dps_(i) = params.gyro_bias_max_dps * unit(rng_);
  for (int i = 0; i < 3; ++i) accel_bias_g_(i) = params.accel_bias_max_mg * 1e-3 * unit(rng_);
}

ImuRaw ImuModel::Sample(const Eigen::Vector3d& rate_rad_s,
                        const Eigen::Vector3d& specific_force_m_s2) {
  ImuRaw raw{};
  for (int i = 0; i < 3; ++i) {
    const double dps =
        rate_rad_s(i) * 180.0 / M_PI + gyro_bias_dps_(i) + gyro_sigma_dps_ * unit_normal_(rng_);
    raw.gyro[i] = ToCounts(dps * params_.gyro_lsb_per_dps);
  }
  for (int i = 0; i < 3; ++i) {
    const double g = specific_force_m_s2(i) / kStandardGravityMS2 + accel_bias_g_(i) +
                     accel_sigma_g_ * unit_normal_(rng_);
    raw.accel[i] = ToCounts(g * params_.accel_lsb_per_g);
  }
  return raw;
}

}  // namespace felis::sim
