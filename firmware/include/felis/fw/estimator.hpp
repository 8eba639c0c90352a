// SPDX-License-Identifier: MIT
// Attitude estimator: the explicit complementary filter of Mahony, Hamel and Pflimlin,
// "Nonlinear Complementary Filters on the Special Orthogonal Group", IEEE TAC 53(5), 2008,
// in its quaternion form, proportional gain only, with the gyro bias calibrated while held
// instead of integrated. Per IMU sample:
//   omega = (gyro_raw - bias) * k_gyro                       (Q20 rad/s, body axes)
//   if the accelerometer is trusted: e = a_hat x v_hat, omega += kp * e
//       (a_hat: measured specific force direction; v_hat: estimated world up in body axes)
//   q <- normalize(q * exp(omega * dt / 2))  (exp to 4th order in the half angle)
// The accelerometer is trusted only when the caller allows it (the phase: held or landed)
// AND |a| lies in a band around the local gravity AND no axis is saturated, so in free fall
// the attitude comes from gyro integration alone. The first trusted sample sets the
// attitude directly (roll and pitch from gravity, yaw 0). Integer-only, no division on the
// per-sample path except inside Normalize3 when the accelerometer is used.
#ifndef FELIS_FW_ESTIMATOR_HPP_
#define FELIS_FW_ESTIMATOR_HPP_

#include <cstdint>

#include "felis/fw/fixed.hpp"
#include "felis/fw/io.hpp"
#include "felis/fw/quaternion.hpp"

namespace felis::fw {

struct EstimatorConfig {
  int32_t gyro_rad_s_per_count_q36 = 0;  // robot::kGyroRadSPerCountQ36
  int64_t half_period_q41 = 0;           // robot::kHalfPeriodQ41
  uint32_t accel_trust_lo_sq = 0;        // |a|^2 band (counts^2) where accel is trusted
  uint32_t accel_trust_hi_sq = 0;
  Q16 kp_per_s;                       // Mahony proportional gain, 1/s
  uint16_t bias_block_samples = 64;   // gyro samples averaged per bias estimate (<= 1024)
  int32_t still_gyro_max_counts = 0;  // |gyro - bias| above this on any axis: not still
};

// Builds the defaults from robot_constants.hpp (see estimator.cpp for the chosen values).
EstimatorConfig DefaultEstimatorConfig();

// The sample's accelerometer summary, also used by the phase detector.
struct AccelInfo {
  uint32_t norm_sq = 0;    // |a|^2 in counts^2 (exact; < 2^32)
  bool saturated = false;  // an axis at full scale (+32767 or -32768)
};
AccelInfo Summarize(const ImuSample& s);

class Estimator {
 public:
  explicit Estimator(const EstimatorConfig& config) : cfg_(config) {}
  void Reset();

  // One IMU sample; `periods` IMU periods elapsed since the previous one (1 normally;
  // larger after dropped samples; 0 skips integration). accel_allowed: the phase permits
  // accelerometer correction (and bias calibration).
  void Update(const ImuSample& s, const AccelInfo& a, uint32_t periods, bool accel_allowed);

  const Quat& attitude() const { return q_; }
  bool initialized() const { return initialized_; }
  bool bias_calibrated() const { return bias_calibrated_; }
  bool accel_used() const { return accel_used_; }    // in the last Update
  bool gyro_saturated() const { return gyro_sat_; }  // in the last Update
  const Q20* rate_rad_s() const { return omega_; }   // bias-corrected body rate, last Update
  const int32_t* bias_counts_q8() const { return bias_q8_; }

 private:
  void CalibrateBias(const ImuSample& s);

  EstimatorConfig cfg_;
  Quat q_;
  Q20 omega_[3];
  int32_t bias_q8_[3] = {0, 0, 0};  // raw counts * 256
  int32_t block_sum_[3] = {0, 0, 0};
  uint16_t block_count_ = 0;
  bool initialized_ = false;
  bool bias_calibrated_ = false;
  bool accel_used_ = false;
  bool gyro_sat_ = false;
};

}  // namespace felis::fw

#endif  // FELIS_FW_ESTIMATOR_HPP_
