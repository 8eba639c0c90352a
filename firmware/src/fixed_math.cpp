// SPDX-License-Identifier: MIT
#include "felis/fw/fixed_math.hpp"

namespace felis::fw {
namespace {

// atan(2^-i) in binary-angle units (2^32 per turn), rounded.
constexpr uint32_t kAtanTable[31] = {
    536870912u, 316933406u, 167458907u, 85004756u, 42667331u, 21354465u, 10679838u, 5340245u,
    2670163u,   1335087u,   667544u,    333772u,   166886u,   83443u,    41722u,    20861u,
    10430u,     5215u,      2608u,      1304u,     652u,      326u,      163u,      81u,
    41u,        20u,        10u,        5u,        3u,        1u,        1u};
constexpr int kCordicIterations = 30;
// 2^30 / prod(sqrt(1 + 2^-2i)), i < 31: the rotation-mode start that cancels CORDIC gain.
constexpr int32_t kCordicInvGainQ30 = 652032874;

// Arithmetic right shift (floor division by 2^n). GCC and Clang define >> on negative
// values as arithmetic (C++20 requires it); this helper keeps that assumption in one place.
constexpr int32_t Asr(int32_t v, int n) {
  return v >> n;
}

// Leading zero bits of x (64 for 0); the GCC/Clang builtin is CLZ on Cortex-M3/M4.
int CountLeadingZeros64(uint64_t x) { return x == 0 ? 64 : __builtin_clzll(x); }

}  // namespace

uint32_t Isqrt64(uint64_t x) {
  // Digit-by-digit (base 4) square root: exact floor, 32 iterations, no division.
  uint64_t rem = x;
  uint64_t root = 0;
  uint64_t bit = uint64_t{1} << 62;
  while (bit > rem) bit >>= 2;
  while (bit != 0) {
    if (rem >= root + bit) {
      rem -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<uint32_t>(root);
}

int32_t InvSqrtRaw(uint64_t x, int frac_in, int frac_out) {
  if (x == 0) return kQMax;
  // Bring x to [2^61, 2^63) with a shift B of the same parity as frac_in, so that
  // 1/sqrt(x / 2^fi) * 2^fo = 2^(fo + (fi + B) / 2) / sqrt(x * 2^B) with s = sqrt(...) in
  // [2^30, 2^31.5): the floor in Isqrt64 costs at most 2^-30 relative.
  int b = CountLeadingZeros64(x) - 1;  // x << b has bit 62 set (or bit 63 if b = -1)
  if (((b - frac_in) & 1) != 0) --b;   // parity; now x << b in [2^61, 2^63)
  const uint64_t xs = b >= 0 ? x << b : x >> -b;
  const uint32_t s = Isqrt64(xs);
  const int a = frac_out + (frac_in + b) / 2;
  if (a >= 63) return kQMax;  // result >= 2^(63 - 31.5): saturated
  if (a < 0) return 0;
  const uint64_t num = uint64_t{1} << a;
  const uint64_t q = (num + s / 2) / s;
  return q > uint64_t{kQMax} ? kQMax : static_cast<int32_t>(q);
}

BinaryAngle Atan2(int32_t y, int32_t x) {
  if (x == 0 && y == 0) return BinaryAngle::FromRaw(0);
  int64_t xl = x;
  int64_t yl = y;
  uint32_t offset = 0;
  if (xl < 0) {  // rotate by 180 deg into the right half plane (CORDIC converges to +-99 deg)
    xl = -xl;
    yl = -yl;
    offset = 0x80000000u;
  }
  // Normalise so max(|x|, |y|) is in [2^28, 2^29): room for the CORDIC gain (1.647 * sqrt 2).
  const int64_t ay = yl < 0 ? -yl : yl;
  const int64_t m = xl > ay ? xl : ay;  // > 0, <= 2^31
  const int msb = 63 - CountLeadingZeros64(static_cast<uint64_t>(m));
  const int shift = msb > 28 ? msb - 28 : 0;
  const int lshift = msb < 28 ? 28 - msb : 0;
  int32_t xi =
      static_cast<int32_t>(shift > 0 ? xl / (int64_t{1} << shift) : xl * (int64_t{1} << lshift));
  int32_t yi =
      static_cast<int32_t>(shift > 0 ? yl / (int64_t{1} << shift) : yl * (int64_t{1} << lshift));
  uint32_t z = 0;
  for (int i = 0; i < kCordicIterations; ++i) {
    // Rotate toward y = 0: direction +1 while y > 0, else -1. Branch-free (the sign mask
    // negates): no data-dependent branches, the same instruction count for every input.
    const int32_t sm = -static_cast<int32_t>(yi <= 0);  // 0 or -1
    const int32_t dx = (Asr(yi, i) ^ sm) - sm;
    const int32_t dy = (Asr(xi, i) ^ sm) - sm;
    const uint32_t um = static_cast<uint32_t>(sm);
    xi += dx;
    yi -= dy;
    z += (kAtanTable[i] ^ um) - um;
  }
  return BinaryAngle::FromRaw(z + offset);
}

SinCosQ30 SinCos(BinaryAngle a) {
  // Fold into [-90, 90] deg: beyond it, use a - 180 deg and negate both results.
  int32_t s = a.Signed();
  bool negate = false;
  if (s > 0x40000000 || s < -0x40000000) {
    s = (a - BinaryAngle::FromRaw(0x80000000u)).Signed();
    negate = true;
  }
  int32_t xi = kCordicInvGainQ30;
  int32_t yi = 0;
  int32_t z = s;  // residual angle, |z| <= 2^30 + sum(table) fits int32
  for (int i = 0; i < kCordicIterations; ++i) {
    // Rotate toward z = 0: direction +1 while z >= 0, else -1 (branch-free, as above).
    const int32_t m = -static_cast<int32_t>(z < 0);  // 0 or -1
    const int32_t dx = (Asr(yi, i) ^ m) - m;
    const int32_t dy = (Asr(xi, i) ^ m) - m;
    xi -= dx;
    yi += dy;
    z -= (static_cast<int32_t>(kAtanTable[i]) ^ m) - m;
  }
  constexpr int32_t kOne = 1 << 30;
  xi = xi > kOne ? kOne : (xi < -kOne ? -kOne : xi);
  yi = yi > kOne ? kOne : (yi < -kOne ? -kOne : yi);
  if (negate) {
    xi = -xi;
    yi = -yi;
  }
  return {Q30::FromRaw(yi), Q30::FromRaw(xi)};
}

bool Normalize3(const int32_t v[3], Q30 out[3]) {
  // Pre-scale so the largest component is in [2^29, 2^30): keeps 29 bits of direction for
  // any input scale (raw accelerometer counts or Q30 vectors alike).
  int64_t w[3] = {v[0], v[1], v[2]};
  int64_t m = 0;
  for (const int64_t c : w) m = (c < 0 ? -c : c) > m ? (c < 0 ? -c : c) : m;
  if (m == 0) {
    for (int i = 0; i < 3; ++i) out[i] = Q30::FromRaw(0);
    return false;
  }
  const int msb = 63 - CountLeadingZeros64(static_cast<uint64_t>(m));  // m <= 2^31
  if (msb > 29) {
    for (int64_t& c : w) c /= int64_t{1} << (msb - 29);
  } else {
    for (int64_t& c : w) c *= int64_t{1} << (29 - msb);
  }
  const uint64_t n2 = static_cast<uint64_t>(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const int64_t inv_q59 = InvSqrtRaw(n2, 0, 59);  // 2^59 / |w| <= 2^30: never saturates
  for (int i = 0; i < 3; ++i) {
    out[i] = Q30::FromRaw(SatToI32(RoundShiftRight(w[i] * inv_q59, 29)));
  }
  return true;
}

}  // namespace felis::fw
