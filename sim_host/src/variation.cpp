// SPDX-License-Identifier: MIT
#include "felis/sim/variation.hpp"

#include <random>

namespace felis::sim {

PostureDeg RandomOrientation(uint64_t seed, double max_pitch_deg) {
  std::mt19937_64 rng(seed ^ 0x0e1e7a7e5ull);
  std::uniform_real_distribution<double> roll(-180.0, 180.0), pitch(-max_pitch_deg, max_pitch_deg);
  const double psi = roll(rng);
  return {psi, pitch(rng)};
}

RobotParams RandomizeParams(RobotParams p, double pct, uint64_t seed) {
  if (pct <= 0) return p;
  std::mt19937_64 rng(seed ^ 0xabcdefull);
  std::uniform_real_distribution<double> u(1.0 - pct / 100.0, 1.0 + pct / 100.0);
  p.body.front_mass_kg *= u(rng);
  p.body.rear_mass_kg *= u(rng);
  p.leg.box_mass_kg *= u(rng);
  p.servo.torque_limit_n_m *= u(rng);
  p.servo.speed_limit_rad_s *= u(rng);
  p.servo.time_constant_s *= u(rng);
  return p;
}

RobotParams WithoutSensorNoise(RobotParams p) {
  p.imu.gyro_noise_dps_rthz = p.imu.accel_noise_ug_rthz = 0;
  p.imu.gyro_bias_max_dps = p.imu.accel_bias_max_mg = 0;
  return p;
}

}  // namespace felis::sim
