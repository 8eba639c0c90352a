// SPDX-License-Identifier: MIT
#include "felis/hal/canbus/units.hpp"

#include "felis/fw/fixed.hpp"

namespace felis::hal::canbus {
namespace {

// 2 pi 1e6 2^8 = 1608495438.6 (urad per turn, Q8): |angle| <= 2^31 keeps the product < 2^62.
constexpr int64_t kUradPerTurnQ8 = 1608495439;
// 2^32 / (2 pi 1e6) 2^24 = 11468322278.4 (binary-angle units per urad, Q24).
constexpr int64_t kBamPerUradQ24 = 11468322278;
constexpr int32_t kUradClamp = 8000000;
constexpr int64_t kMicroPerUnit = 1000000;

}  // namespace

int32_t AngleToUrad(fw::BinaryAngle angle) {
  return static_cast<int32_t>(fw::RoundShiftRight(int64_t{angle.Signed()} * kUradPerTurnQ8, 40));
}

fw::BinaryAngle UradToAngle(int32_t urad) {
  const int32_t u = fw::Clamp(urad, -kUradClamp, kUradClamp);
  const int64_t bam = fw::RoundShiftRight(int64_t{u} * kBamPerUradQ24, 24);
  return fw::BinaryAngle::FromRaw(static_cast<uint32_t>(bam));  // modulo 2^32: wraps
}

int32_t Q16ToMicro(fw::Q16 v) {
  return fw::SatToI32(fw::RoundShiftRight(int64_t{v.raw()} * kMicroPerUnit, 16));
}

fw::Q16 MicroToQ16(int32_t micro) {
  // Rounded to nearest, ties away from zero. A 64-bit division (__aeabi_ldivmod on Cortex-M)
  // runs once per servo reply, 2 kHz at most.
  const int64_t num = int64_t{micro} * 65536;
  const int64_t half = kMicroPerUnit / 2;
  const int64_t q = num >= 0 ? (num + half) / kMicroPerUnit : -((-num + half) / kMicroPerUnit);
  return fw::Q16::FromRaw(fw::SatToI32(q));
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

}  // namespace felis::hal::canbus
