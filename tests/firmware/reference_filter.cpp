// SPDX-License-Identifier: MIT
#include "reference_filter.hpp"

#include <cmath>

namespace felis::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

Quatd Normalized(const Quatd& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

}  // namespace

Quatd Mul(const Quatd& a, const Quatd& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

double AngleBetweenDeg(const Quatd& a, const Quatd& b) {
  double d = std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
  const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
  d = std::fmin(1.0, d / (na * nb));
  // 2 asin(|vector part of a* b|) is better conditioned than 2 acos(d) near zero.
  const Quatd ac{a[0], -a[1], -a[2], -a[3]};
  const Quatd r = Mul(ac, b);
  const double v = std::sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]) / (na * nb);
  return 2 * std::atan2(v, d) * 180 / kPi;
}

void PsiThetaDeg(const Quatd& q, double* psi, double* theta) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x),
               r22 = w * w - x * x - y * y + z * z;
  *psi = std::atan2(r21, r22) * 180 / kPi;
  *theta = std::atan2(r20, std::hypot(r21, r22)) * 180 / kPi;
}

Quatd ToDouble(const fw::Quat& q) {
  const double s = 1.0 / (1 << 30);
  return {q.w.raw() * s, q.x.raw() * s, q.y.raw() * s, q.z.raw() * s};
}

void ReferenceFilter::Update(const fw::ImuSample& s, unsigned periods, bool accel_allowed) {
  const double k = kPi / 180 / 16.4;  // rad/s per count: +-2000 dps full scale
  double w[3];
  for (int i = 0; i < 3; ++i) w[i] = (s.gyro_raw[i] - bias_[i]) * k;
  const fw::AccelInfo a = fw::Summarize(s);
  const bool trusted = accel_allowed && !a.saturated && a.norm_sq >= cfg_.accel_trust_lo_sq &&
                       a.norm_sq <= cfg_.accel_trust_hi_sq;
  if (trusted) {
    const double n = std::sqrt(static_cast<double>(a.norm_sq));
    const double ah[3] = {s.accel_raw[0] / n, s.accel_raw[1] / n, s.accel_raw[2] / n};
    if (!initialized_) {
      const double psi = std::atan2(ah[1], ah[2]);
      const double theta = std::atan2(ah[0], std::hypot(ah[1], ah[2]));
      const Quatd qy{std::cos(-theta / 2), 0, std::sin(-theta / 2), 0};
      const Quatd qx{std::cos(psi / 2), std::sin(psi / 2), 0, 0};
      q_ = Mul(qy, qx);
      initialized_ = true;
    }
    const double qw = q_[0], qx = q_[1], qy = q_[2], qz = q_[3];
    const double v[3] = {2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx),
                         qw * qw - qx * qx - qy * qy + qz * qz};
    const double e[3] = {ah[1] * v[2] - ah[2] * v[1], ah[2] * v[0] - ah[0] * v[2],
                         ah[0] * v[1] - ah[1] * v[0]};
    const double kp = cfg_.kp_per_s.raw() / 65536.0;
    for (int i = 0; i < 3; ++i) w[i] += kp * e[i];
    // Bias blocks, as the firmware (stillness against the current bias estimate).
    bool still = true;
    for (int i = 0; i < 3; ++i) {
      if (std::fabs(s.gyro_raw[i] - bias_[i]) > cfg_.still_gyro_max_counts) still = false;
    }
    if (!still) {
      count_ = 0;
      sum_[0] = sum_[1] = sum_[2] = 0;
    } else {
      for (int i = 0; i < 3; ++i) sum_[i] += s.gyro_raw[i];
      if (++count_ >= cfg_.bias_block_samples) {
        for (int i = 0; i < 3; ++i) {
          bias_[i] = sum_[i] / count_;
          sum_[i] = 0;
        }
        count_ = 0;
      }
    }
  }
  if (periods == 0) return;
  const double dt = 1e-3 * periods;
  const double h[3] = {w[0] * dt / 2, w[1] * dt / 2, w[2] * dt / 2};
  const double hn = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  const double sc = hn > 0 ? std::sin(hn) / hn : 1.0;
  q_ = Normalized(Mul(q_, Quatd{std::cos(hn), h[0] * sc, h[1] * sc, h[2] * sc}));
}

}  // namespace felis::test
