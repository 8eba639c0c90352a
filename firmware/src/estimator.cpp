// SPDX-License-Identifier: MIT
#include "felis/fw/estimator.hpp"

#include "felis/fw/fixed_math.hpp"
#include "felis/fw/posture.hpp"
#include "felis/fw/robot_constants.hpp"

namespace felis::fw {
namespace {

// |a| in [0.85, 1.15] x local g: the held robot reads 1 g +- noise (a few counts), while a
// falling one reads ~0 plus centripetal terms; the band is wide enough for hand tremor.
constexpr int32_t kTrustLoPercent = 85;
constexpr int32_t kTrustHiPercent = 115;

uint32_t PercentSq(int32_t counts, int32_t percent) {
  const int64_t v = int64_t{counts} * percent;
  return static_cast<uint32_t>(v * v / 10000);
}

Q30 Cross(Q30 a1, Q30 a2, Q30 b1, Q30 b2) {  // a1 * b2 - a2 * b1
  const int64_t p = int64_t{a1.raw()} * b2.raw() - int64_t{a2.raw()} * b1.raw();
  return Q30::FromRaw(SatToI32(RoundShiftRight(p, 30)));
}

}  // namespace

EstimatorConfig DefaultEstimatorConfig() {
  EstimatorConfig c;
  c.gyro_rad_s_per_count_q36 = robot::kGyroRadSPerCountQ36;
  c.half_period_q41 = robot::kHalfPeriodQ41;
  c.accel_trust_lo_sq = PercentSq(robot::kLocalGravityCounts, kTrustLoPercent);
  c.accel_trust_hi_sq = PercentSq(robot::kLocalGravityCounts, kTrustHiPercent);
  c.kp_per_s = Q16::FromInt(2);  // time constant 0.5 s: rejects noise, tracks slow tilt
  c.bias_block_samples = 64;
  c.still_gyro_max_counts = 82;  // 5 dps at 16.4 LSB/dps
  return c;
}

AccelInfo Summarize(const ImuSample& s) {
  AccelInfo info;
  // Each square is <= 2^30 and three of them < 2^32: exact in 32 bits, never saturates.
  uint32_t n2 = 0;
  for (const int16_t a : s.accel_raw) {
    n2 += static_cast<uint32_t>(int32_t{a} * a);
    if (a == INT16_MAX || a == INT16_MIN) info.saturated = true;
  }
  info.norm_sq = n2;
  return info;
}

void Estimator::Reset() {
  *this = Estimator(cfg_);
}

void Estimator::CalibrateBias(const ImuSample& s) {
  for (int i = 0; i < 3; ++i) {
    const int32_t dev = s.gyro_raw[i] * 256 - bias_q8_[i];
    if (dev > cfg_.still_gyro_max_counts * 256 || dev < -cfg_.still_gyro_max_counts * 256) {
      block_count_ = 0;  // moving: start the block again
      block_sum_[0] = block_sum_[1] = block_sum_[2] = 0;
      return;
    }
  }
  for (int i = 0; i < 3; ++i) block_sum_[i] += s.gyro_raw[i];
  if (++block_count_ < cfg_.bias_block_samples) return;
  for (int i = 0; i < 3; ++i) {
    // Mean * 256, rounded; |sum| <= 1024 * 32768 = 2^25, * 256 fits int64 trivially.
    const int64_t scaled = int64_t{block_sum_[i]} * 256;
    const int64_t n = block_count_;
    bias_q8_[i] = static_cast<int32_t>((scaled >= 0 ? scaled + n / 2 : scaled - n / 2) / n);
    block_sum_[i] = 0;
  }
  block_count_ = 0;
  bias_calibrated_ = true;
}

void Estimator::Update(const ImuSample& s, const AccelInfo& a, uint32_t periods,
                       bool accel_allowed) {
  gyro_sat_ = false;
  for (int i = 0; i < 3; ++i) {
    if (s.gyro_raw[i] == INT16_MAX || s.gyro_raw[i] == INT16_MIN) gyro_sat_ = true;
    // (raw * 256 - bias_q8) * k_q36 / 2^24 = Q20; |product| < 2^24 * 2^27 = 2^51.
    // |raw * 256| <= 2^23 and the bias is a mean of raw * 256: |counts_q8| <= 2^24, an int32,
    // so the product is one 32x32 -> 64 multiply.
    const int32_t counts_q8 = int32_t{s.gyro_raw[i]} * 256 - bias_q8_[i];
    omega_[i] = Q20::FromRaw(
        SatToI32(RoundShiftRight(int64_t{counts_q8} * cfg_.gyro_rad_s_per_count_q36, 24)));
  }
  const bool trusted = accel_allowed && !a.saturated && a.norm_sq >= cfg_.accel_trust_lo_sq &&
                       a.norm_sq <= cfg_.accel_trust_hi_sq;
  accel_used_ = false;
  if (trusted) {
    const int32_t av[3] = {s.accel_raw[0], s.accel_raw[1], s.accel_raw[2]};
    Q30 ahat[3];
    if (Normalize3(av, ahat)) {  // never false here: |a|^2 >= the band's low end > 0
      if (!initialized_) {
        // Roll and pitch from gravity, yaw 0 (R = Ry(-theta) Rx(psi)): the up vector in body
        // axes is (sin theta, cos theta sin psi, cos theta cos psi).
        const uint32_t h = Isqrt64(static_cast<uint64_t>(int64_t{ahat[1].raw()} * ahat[1].raw() +
                                                         int64_t{ahat[2].raw()} * ahat[2].raw()));
        q_ = FromPsiTheta(Atan2(ahat[1].raw(), ahat[2].raw()),
                          Atan2(ahat[0].raw(), static_cast<int32_t>(h)));
        initialized_ = true;
      }
      Q30 v[3];
      UpInBody(q_, v);
      const Q30 e[3] = {Cross(ahat[1], ahat[2], v[1], v[2]), Cross(ahat[2], ahat[0], v[2], v[0]),
                        Cross(ahat[0], ahat[1], v[0], v[1])};
      for (int i = 0; i < 3; ++i) omega_[i] += Mul<20>(cfg_.kp_per_s, e[i]);
      accel_used_ = true;
      CalibrateBias(s);
    }
  }
  if (periods == 0) return;
  // Half-angle increment h = omega * dt / 2 in Q30 rad; |omega| < 2^31 Q20, k < 2^31.
  // After the clamp |h| <= 2^29: int32, so the squares and products below are 32x32 -> 64.
  int32_t h[3];
  const int64_t n = periods > 16 ? 16 : periods;
  for (int i = 0; i < 3; ++i) {
    const int64_t v = RoundShiftRight(int64_t{omega_[i].raw()} * cfg_.half_period_q41, 31) * n;
    h[i] = static_cast<int32_t>(v > (1 << 29) ? (1 << 29) : (v < -(1 << 29) ? -(1 << 29) : v));
  }
  // exp(h) = (cos|h|, h sin|h| / |h|) = (1 - h2/2 + h2^2/24, h (1 - h2/6 + h2^2/120)),
  // truncation error below |h|^6 / 720 (< 2^-34 at the gyro's full scale).
  // |h| <= 2^29 per axis: h2 < 3 * 2^28 and h4 < 9 * 2^26 fit int32 (cheap division), and
  // sc in (2^30 - 2^27, 2^30 + 2^23).
  const int32_t h2 = static_cast<int32_t>(
      RoundShiftRight(int64_t{h[0]} * h[0] + int64_t{h[1]} * h[1] + int64_t{h[2]} * h[2], 30));
  const int32_t h4 = static_cast<int32_t>(RoundShiftRight(int64_t{h2} * h2, 30));
  constexpr int32_t kOne = 1 << 30;
  const int32_t c = kOne - static_cast<int32_t>(RoundShiftRight(h2, 1)) + h4 / 24;
  const int32_t sc = kOne - h2 / 6 + h4 / 120;
  Quat dq;
  dq.w = Q30::FromRaw(c);
  dq.x = Q30::FromRaw(SatToI32(RoundShiftRight(int64_t{h[0]} * sc, 30)));
  dq.y = Q30::FromRaw(SatToI32(RoundShiftRight(int64_t{h[1]} * sc, 30)));
  dq.z = Q30::FromRaw(SatToI32(RoundShiftRight(int64_t{h[2]} * sc, 30)));
  q_ = Normalize(Multiply(q_, dq));
}

}  // namespace felis::fw
