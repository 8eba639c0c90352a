// SPDX-License-Identifier: MIT
#include "felis/fw/posture.hpp"

#include "felis/fw/fixed_math.hpp"

namespace felis::fw {

Posture PostureFromQuat(const Quat& q) {
  Q30 up[3];
  UpInBody(q, up);  // (R20, R21, R22)
  const int64_t h2 = int64_t{up[1].raw()} * up[1].raw() + int64_t{up[2].raw()} * up[2].raw();
  const uint32_t h_q30 = Isqrt64(static_cast<uint64_t>(h2));  // <= 2^30.5 for |up| <= 1
  Posture p;
  p.psi = Atan2(up[1].raw(), up[2].raw());
  p.theta = Atan2(up[0].raw(), static_cast<int32_t>(h_q30));
  return p;
}

}  // namespace felis::fw
