// SPDX-License-Identifier: MIT
#include "felis/fw/quaternion.hpp"

#include "felis/fw/fixed_math.hpp"

namespace felis::fw {
namespace {

constexpr int64_t kOneQ30 = int64_t{1} << 30;

int64_t P(Q30 a, Q30 b) {
  return int64_t{a.raw()} * b.raw();
}  // Q60, |.| <= 2^60
Q30 Round60(int64_t v) {
  return Q30::FromRaw(SatToI32(RoundShiftRight(v, 30)));
}

}  // namespace

Quat Multiply(const Quat& a, const Quat& b) {
  // Each sum of four Q60 products is below 2^62 for |components| <= 1.
  Quat r;
  r.w = Round60(P(a.w, b.w) - P(a.x, b.x) - P(a.y, b.y) - P(a.z, b.z));
  r.x = Round60(P(a.w, b.x) + P(a.x, b.w) + P(a.y, b.z) - P(a.z, b.y));
  r.y = Round60(P(a.w, b.y) - P(a.x, b.z) + P(a.y, b.w) + P(a.z, b.x));
  r.z = Round60(P(a.w, b.z) + P(a.x, b.y) - P(a.y, b.x) + P(a.z, b.w));
  return r;
}

Quat Normalize(const Quat& q) {
  const int64_t n2_q60 = P(q.w, q.w) + P(q.x, q.x) + P(q.y, q.y) + P(q.z, q.z);
  if (n2_q60 == 0) return Quat{};
  const int64_t n2_q30 = RoundShiftRight(n2_q60, 30);
  int32_t inv_q30;  // both branches fit int32: one 32x32 multiply per component below
  const int64_t dev = n2_q30 - kOneQ30;
  if (dev > -(1 << 14) && dev < (1 << 14)) {
    // 1/sqrt(1 + d) = 1 - d/2 + O(d^2); |d| < 2^-16 leaves an error below 2^-33.
    inv_q30 = static_cast<int32_t>(kOneQ30 - RoundShiftRight(dev, 1));
  } else {
    inv_q30 = InvSqrtRaw(static_cast<uint64_t>(n2_q60), 60, 30);
  }
  Quat r;
  r.w = Round60(int64_t{q.w.raw()} * inv_q30);
  r.x = Round60(int64_t{q.x.raw()} * inv_q30);
  r.y = Round60(int64_t{q.y.raw()} * inv_q30);
  r.z = Round60(int64_t{q.z.raw()} * inv_q30);
  return r;
}

void UpInBody(const Quat& q, Q30 up[3]) {
  // R20 = 2(xz - wy), R21 = 2(yz + wx), R22 = w^2 - x^2 - y^2 + z^2 (Q60 sums, < 2^62).
  up[0] = Round60(2 * (P(q.x, q.z) - P(q.w, q.y)));
  up[1] = Round60(2 * (P(q.y, q.z) + P(q.w, q.x)));
  up[2] = Round60(P(q.w, q.w) - P(q.x, q.x) - P(q.y, q.y) + P(q.z, q.z));
}

Quat FromPsiTheta(BinaryAngle psi, BinaryAngle theta) {
  // Ry(-theta): (cos(-theta/2), 0, sin(-theta/2), 0); Rx(psi): (cos(psi/2), sin(psi/2), 0, 0).
  const SinCosQ30 hp = SinCos(psi.HalfSigned());
  const SinCosQ30 ht = SinCos((-theta).HalfSigned());
  Quat qy;
  qy.w = ht.cos;
  qy.y = ht.sin;
  Quat qx;
  qx.w = hp.cos;
  qx.x = hp.sin;
  return Multiply(qy, qx);
}

}  // namespace felis::fw
