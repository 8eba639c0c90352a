// SPDX-License-Identifier: MIT
#include "felis/hal/socketcan/units.hpp"

namespace felis::hal::socketcan {
namespace {

// 2 pi 1e6 2^8 = 1608495438.6 (urad per turn, Q8): |angle| <= 2^31 keeps the product < 2^62.
constexpr int64_t kUradPerTurnQ8 = 1608495439;
// 2^32 / (2 pi 1e6) 2^24 = 11468322278.4 (binary-angle units per urad, Q24).
constexpr int64_t kBamPerUradQ24 = 11468322278;
constexpr int32_t kUradClamp = 8000000;

int64_t RoundShift(int64_t v, int s) {
  const int64_t half = int64_t{1} << (s - 1);
  return v >= 0 ? (v + half) >> s : -((-v + half) >> s);
}

int32_t Sat32(int64_t v) {
  return v > INT32_MAX ? INT32_MAX : (v < INT32_MIN ? INT32_MIN : static_cast<int32_t>(v));
}

}  // namespace

int32_t AngleToUrad(fw::BinaryAngle angle) {
  return static_cast<int32_t>(RoundShift(int64_t{angle.Signed()} * kUradPerTurnQ8, 40));
}

fw::BinaryAngle UradToAngle(int32_t urad) {
  const int32_t u = urad > kUradClamp ? kUradClamp : (urad < -kUradClamp ? -kUradClamp : urad);
  const int64_t bam = RoundShift(int64_t{u} * kBamPerUradQ24, 24);
  return fw::BinaryAngle::FromRaw(static_cast<uint32_t>(bam));  // modulo 2^32: wraps
}

int32_t Q16ToMicro(fw::Q16 v) {
  return Sat32(RoundShift(int64_t{v.raw()} * 1000000, 16));
}

fw::Q16 MicroToQ16(int32_t micro) {
  const int64_t num = int64_t{micro} * 65536;
  const int64_t q = num >= 0 ? (num + 500000) / 1000000 : -((-num + 500000) / 1000000);
  return fw::Q16::FromRaw(Sat32(q));
}

can::MitCommand ToMitCommand(const fw::ServoCommand& cmd, int32_t kd_velocity_unm_s_per_rad) {
  can::MitCommand m;
  m.position_urad = AngleToUrad(cmd.target);
  m.velocity_urad_s = cmd.enabled ? Q16ToMicro(cmd.velocity_rad_s) : 0;
  m.kp_unm_per_rad = 0;
  m.kd_unm_s_per_rad = kd_velocity_unm_s_per_rad;
  m.torque_unm = 0;
  return m;
}

fw::ServoFeedback FromMitReply(const can::MitReply& reply, uint32_t timestamp_us) {
  fw::ServoFeedback f;
  f.angle = UradToAngle(reply.position_urad);
  f.velocity_rad_s = MicroToQ16(reply.velocity_urad_s);
  f.timestamp_us = timestamp_us;
  return f;
}

}  // namespace felis::hal::socketcan
