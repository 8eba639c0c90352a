// SPDX-License-Identifier: MIT
#include "felis/fw/posture.hpp"

#include "felis/fw/fixed_math.hpp"

namespace felis::fw {
namespace {

// Iterations before the first look at the bins: the remaining error is then at most
// sum(atan 2^-i, i >= 10) ~ 2 * atan(2^-10) = 0.11 deg, so with 11.25 deg bins about one
// policy tick in 25 finds an edge that close (psi or theta) and finishes the CORDIC.
constexpr int kEarlyIterations = 10;

struct PostureCordic {
  Atan2Cordic psi;
  Atan2Cordic theta;
};

PostureCordic StartPosture(const Quat& q) {
  Q30 up[3];
  UpInBody(q, up);  // (R20, R21, R22)
  const int64_t h2 = int64_t{up[1].raw()} * up[1].raw() + int64_t{up[2].raw()} * up[2].raw();
  const uint32_t h_q30 = Isqrt64(static_cast<uint64_t>(h2));  // <= 2^30.5 for |up| <= 1
  return {Atan2Cordic(up[1].raw(), up[2].raw()),
          Atan2Cordic(up[0].raw(), static_cast<int32_t>(h_q30))};
}

bool ReadsSignedAngle(const StateSpace& s) {
  for (int i = 0; i < s.num_dims && i < kMaxStateDims; ++i) {
    const StateDim& d = s.dim[i];
    if (!d.wrap && (d.feature == Feature::kPsi || d.feature == Feature::kTheta)) return true;
  }
  return false;
}

}  // namespace

Posture PostureFromQuat(const Quat& q) {
  PostureCordic c = StartPosture(q);
  c.psi.RunTo(kCordicIterations);
  c.theta.RunTo(kCordicIterations);
  Posture p;
  p.psi = c.psi.angle();
  p.theta = c.theta.angle();
  return p;
}

uint32_t StateIndexFromQuat(const StateSpace& s, const Quat& q, FeatureVector f) {
  PostureCordic c = StartPosture(q);
  c.psi.RunTo(kEarlyIterations);
  c.theta.RunTo(kEarlyIterations);
  // The finished angles lie in [angle - bound, angle + bound]. Every dimension reads one
  // feature through a monotone quantizer (non-wrapping: of the signed value; wrapping: of
  // the offset from lo mod 2^32, whose one jump is a bin edge), so equal indices at both
  // ends of the intervals mean the same index everywhere inside, the finished one included.
  // A non-wrapping psi/theta dimension is not monotone across the +-180 deg jump of
  // Signed(): an interval over it is decided by finishing.
  const BinaryAngle psi_e = BinaryAngle::FromRaw(c.psi.bound_lsb());
  const BinaryAngle theta_e = BinaryAngle::FromRaw(c.theta.bound_lsb());
  const BinaryAngle psi_lo = c.psi.angle() - psi_e;
  const BinaryAngle psi_hi = c.psi.angle() + psi_e;
  const BinaryAngle theta_lo = c.theta.angle() - theta_e;
  const BinaryAngle theta_hi = c.theta.angle() + theta_e;
  const bool jumps = psi_lo.Signed() > psi_hi.Signed() || theta_lo.Signed() > theta_hi.Signed();
  if (!jumps || !ReadsSignedAngle(s)) {
    f.Set(Feature::kPsi, psi_lo.Signed());
    f.Set(Feature::kTheta, theta_lo.Signed());
    const uint32_t lo = StateIndex(s, f);
    f.Set(Feature::kPsi, psi_hi.Signed());
    f.Set(Feature::kTheta, theta_hi.Signed());
    if (StateIndex(s, f) == lo) return lo;
  }
  c.psi.RunTo(kCordicIterations);
  c.theta.RunTo(kCordicIterations);
  f.Set(Feature::kPsi, c.psi.angle().Signed());
  f.Set(Feature::kTheta, c.theta.angle().Signed());
  return StateIndex(s, f);
}

}  // namespace felis::fw
