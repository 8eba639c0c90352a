// SPDX-License-Identifier: MIT
// Unit quaternions in Q30 (w, x, y, z), rotating body vectors into the world frame
// (v_world = q v_body q*), Hamilton convention.
#ifndef FELIS_FW_QUATERNION_HPP_
#define FELIS_FW_QUATERNION_HPP_

#include "felis/fw/angle.hpp"
#include "felis/fw/fixed.hpp"

namespace felis::fw {

struct Quat {
  Q30 w = Q30::FromRaw(1 << 30);
  Q30 x;
  Q30 y;
  Q30 z;
};

// Hamilton product a * b, each component rounded once from an exact int64 sum.
Quat Multiply(const Quat& a, const Quat& b);

// Rescale to unit norm. Near unit norm (the per-tick case) one Newton step of the inverse
// square root, pure multiplies; otherwise the exact path. The zero quaternion gives identity.
Quat Normalize(const Quat& q);

// World up (0, 0, 1) in body axes: the bottom row (R20, R21, R22) of R (body -> world).
void UpInBody(const Quat& q, Q30 up[3]);

// The attitude R = Ry(-theta) * Rx(psi) (yaw 0) of the pinned convention.
Quat FromPsiTheta(BinaryAngle psi, BinaryAngle theta);

}  // namespace felis::fw

#endif  // FELIS_FW_QUATERNION_HPP_
