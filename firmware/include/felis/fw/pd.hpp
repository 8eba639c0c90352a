// SPDX-License-Identifier: MIT
// The paper's PD servo law (Sec. II-B): u = Kp (target - angle) - Kd omega, u the servo's
// velocity-like command (its "voltage", here rad/s), saturated at the servo speed limit.
// Computed in one int64 accumulator in Q48 rad/s and rounded once to Q16: within 0.5 LSB
// of the exact law for the quantized gains (the gains' own rounding adds < 0.2 LSB).
#ifndef FELIS_FW_PD_HPP_
#define FELIS_FW_PD_HPP_

#include <cstdint>

#include "felis/fw/angle.hpp"
#include "felis/fw/fixed.hpp"

namespace felis::fw {

struct PdGains {
  int64_t kp_rad_s_per_ba_q48 = 0;  // Kp * 2 pi / 2^32 per binary-angle count, Q48 rad/s
  int64_t kd_q32 = 0;               // Kd (dimensionless), Q32; |Kd| < 2^4
  Q16 limit_rad_s;                  // |u| <= limit
};

// Velocities beyond +-1024 rad/s are clamped before the product so it cannot overflow.
inline constexpr int32_t kPdMaxOmegaQ16 = 1 << 26;

constexpr Q16 PdCommand(const PdGains& g, BinaryAngle target, BinaryAngle angle, Q16 omega) {
  const int64_t err_ba = (target - angle).Signed();  // shortest way round, [-180, 180)
  int64_t w = omega.raw();
  w = Clamp<int64_t>(w, -kPdMaxOmegaQ16, kPdMaxOmegaQ16);
  // |err| <= 2^31 and kp < 2^30 (Kp < 2600 /s); |w| <= 2^26 and kd < 2^36: no overflow.
  const int64_t acc_q48 = err_ba * g.kp_rad_s_per_ba_q48 - w * g.kd_q32;
  const int64_t u = RoundShiftRight(acc_q48, 32);
  const int64_t lim = g.limit_rad_s.raw();
  return Q16::FromRaw(static_cast<int32_t>(Clamp(u, -lim, lim)));
}

}  // namespace felis::fw

#endif  // FELIS_FW_PD_HPP_
