// SPDX-License-Identifier: MIT
// Posture angles of the pinned convention (docs/design.md, "Posture angles"): the front body's
// attitude is R = Rz(yaw) Ry(-theta) Rx(psi); theta = asin(R20) is the pitch of the long
// axis above horizontal (head up positive), psi = atan2(R21, R22) the roll about it.
// (psi, theta) = (180, 0) deg is upside down, (90, 0) on the left side, (0, 0) on its feet.
#ifndef FELIS_FW_POSTURE_HPP_
#define FELIS_FW_POSTURE_HPP_

#include "felis/fw/angle.hpp"
#include "felis/fw/quaternion.hpp"
#include "felis/fw/state.hpp"

namespace felis::fw {

struct Posture {
  BinaryAngle psi;
  BinaryAngle theta;  // in [-90, 90] deg
};

// theta is computed as atan2(R20, sqrt(R21^2 + R22^2)) (= asin(R20) for a unit quaternion,
// better conditioned near +-90 deg); error within kAtan2MaxErrorLsb plus the quaternion's
// rounding (a few Q30 LSB).
Posture PostureFromQuat(const Quat& q);

// StateIndex(s, f) with f's psi and theta replaced by PostureFromQuat(q): the same index,
// bit for bit, for fewer instructions. The two CORDICs stop after a few iterations when no
// bin edge of s lies within their remaining error bound (Atan2Cordic::bound_lsb), and run
// to the end otherwise. The policy tick's quantizer (Controller::Policy).
uint32_t StateIndexFromQuat(const StateSpace& s, const Quat& q, FeatureVector f);

}  // namespace felis::fw

#endif  // FELIS_FW_POSTURE_HPP_
