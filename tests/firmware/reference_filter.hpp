// SPDX-License-Identifier: MIT
// Test-only double-precision implementation of the same filter as fw::Estimator (Mahony,
// Hamel, Pflimlin 2008, proportional gain, gyro bias by block averages while still,
// first trusted accelerometer sample sets roll and pitch). Its accelerometer trust and
// stillness decisions use the same integer thresholds, so the two filters take the same
// branches and any difference is arithmetic: the quantity the fixed-point test bounds.
// Integration uses the exact exponential, where the firmware uses a 4th-order expansion.
#ifndef FELIS_TESTS_FIRMWARE_REFERENCE_FILTER_HPP_
#define FELIS_TESTS_FIRMWARE_REFERENCE_FILTER_HPP_

#include <array>

#include "felis/fw/estimator.hpp"

namespace felis::test {

using Quatd = std::array<double, 4>;  // w, x, y, z

Quatd Mul(const Quatd& a, const Quatd& b);
// Rotation angle between two attitudes, degrees.
double AngleBetweenDeg(const Quatd& a, const Quatd& b);
// psi, theta (degrees) of the pinned convention.
void PsiThetaDeg(const Quatd& q, double* psi, double* theta);
Quatd ToDouble(const fw::Quat& q);

class ReferenceFilter {
 public:
  explicit ReferenceFilter(const fw::EstimatorConfig& c) : cfg_(c) {}
  void Update(const fw::ImuSample& s, unsigned periods, bool accel_allowed);
  const Quatd& q() const { return q_; }
  bool initialized() const { return initialized_; }

 private:
  fw::EstimatorConfig cfg_;
  Quatd q_{1, 0, 0, 0};
  double bias_[3] = {0, 0, 0};  // counts
  double sum_[3] = {0, 0, 0};
  int count_ = 0;
  bool initialized_ = false;
};

}  // namespace felis::test

#endif  // FELIS_TESTS_FIRMWARE_REFERENCE_FILTER_HPP_
