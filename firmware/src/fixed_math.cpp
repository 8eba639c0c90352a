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
// kAtanTail[n] = sum of kAtanTable[i] for n <= i < kCordicIterations (kAtanTail[30] = 0).
struct AtanTail {
  uint32_t v[kCordicIterations + 1];
};
constexpr AtanTail MakeAtanTail() {
  AtanTail t{};
  for (int n = kCordicIterations - 1; n >= 0; --n) t.v[n] = t.v[n + 1] + kAtanTable[n];
  return t;
}
constexpr AtanTail kAtanTailTable = MakeAtanTail();
constexpr const uint32_t* kAtanTail = kAtanTailTable.v;
// 2^30 / prod(sqrt(1 + 2^-2i)), i < 31: the rotation-mode start that cancels CORDIC gain.
constexpr int32_t kCordicInvGainQ30 = 652032874;

// Arithmetic right shift (floor division by 2^n). GCC and Clang define >> on negative
// values as arithmetic (C++20 requires it); this helper keeps that assumption in one place.
constexpr int32_t Asr(int32_t v, int n) {
  return v >> n;
}

// Leading zero bits of x (64 for 0); the GCC/Clang builtin is CLZ on Cortex-M3/M4.
int CountLeadingZeros64(uint64_t x) {
  return x == 0 ? 64 : __builtin_clzll(x);
}

// v / 2^n truncated toward zero (C++ division), n in [1, 62]: a floor shift after adding
// 2^n - 1 to negative values.
constexpr int64_t DivPow2(int64_t v, int n) {
  return (v + ((v >> 63) & ((int64_t{1} << n) - 1))) >> n;
}

uint32_t Isqrt32(uint32_t u) {
  // Integer Newton (Heron) from above: any start >= floor(sqrt(u)) decreases monotonically
  // to floor(sqrt(u)) and the first non-decreasing step stops it (Crandall & Pomerance,
  // "Prime Numbers", Algorithm 9.2.11). u > 0; 0xFFFF >= sqrt(2^32 - 1), and s never drops
  // below floor(sqrt(u)), so s + u / s < 2^18. UDIV is one instruction on M3/M4.
  uint32_t s = 0xFFFFu;
  for (;;) {
    const uint32_t t = (s + u / s) / 2;
    if (t >= s) return s;
    s = t;
  }
}

}  // namespace

uint32_t Isqrt64(uint64_t x) {
  // Exact floor(sqrt(x)) with 32-bit divisions only: scale x by 4^k to y in [2^62, 2^64)
  // (floor(floor(sqrt(y)) / 2^k) = floor(sqrt(x))), take the 16-bit root s0 of y's top word,
  // one Newton step for the low 16 bits (d = (y - (s0 2^16)^2) / (2 s0 2^16), which fits a
  // 32-bit quotient since y - (s0 2^16)^2 < (2 s0 + 1) 2^32), then correct the last unit by
  // comparing squares (the step is off by at most a few units).
  if (x == 0) return 0;
  const int k = CountLeadingZeros64(x) / 2;
  const uint64_t y = x << (2 * k);
  const uint32_t u = static_cast<uint32_t>(y >> 32);   // >= 2^30
  const uint32_t s0 = Isqrt32(u);                      // in [2^15, 2^16)
  const uint64_t rem = y - (uint64_t{s0} * s0 << 32);  // < (2 s0 + 1) 2^32
  const uint32_t d = static_cast<uint32_t>(rem >> 17) / s0;
  uint64_t r = (uint64_t{s0} << 16) + d;
  if (r > 0xFFFFFFFFu) r = 0xFFFFFFFFu;
  while (r * r > y) --r;
  while (r < 0xFFFFFFFFu && (r + 1) * (r + 1) <= y) ++r;
  return static_cast<uint32_t>(r >> k);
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

Atan2Cordic::Atan2Cordic(int32_t y, int32_t x) {
  if (x == 0 && y == 0) {  // angle 0, nothing to iterate
    done_ = kCordicIterations;
    return;
  }
  // x < 0: rotate by 180 deg, (x, y) -> (-x, -y), into the right half plane (CORDIC
  // converges to +-99 deg). Magnitudes in uint32 hold |INT32_MIN| = 2^31.
  const bool left = x < 0;
  uint32_t ax = left ? 0u - static_cast<uint32_t>(x) : static_cast<uint32_t>(x);
  uint32_t ay = y < 0 ? 0u - static_cast<uint32_t>(y) : static_cast<uint32_t>(y);
  const bool y_negative = left ? y > 0 : y < 0;  // sign of the rotated y
  if (left) z_ = 0x80000000u;
  // Normalise so max(|x|, |y|) is in [2^28, 2^29): room for the CORDIC gain (1.647 * sqrt 2).
  // Scaling the magnitudes truncates toward zero, as a signed division by 2^shift would.
  const uint32_t m = ax > ay ? ax : ay;  // > 0, <= 2^31
  const int msb = 31 - __builtin_clz(m);
  if (msb > 28) {
    ax >>= msb - 28;
    ay >>= msb - 28;
  } else {
    ax <<= 28 - msb;
    ay <<= 28 - msb;
  }
  x_ = static_cast<int32_t>(ax);
  y_ = y_negative ? -static_cast<int32_t>(ay) : static_cast<int32_t>(ay);
}

void Atan2Cordic::RunTo(int iterations) {
  if (iterations > kCordicIterations) iterations = kCordicIterations;
  int32_t xi = x_;
  int32_t yi = y_;
  uint32_t z = z_;
  for (int i = done_; i < iterations; ++i) {
    // Rotate toward y = 0: direction +1 while y > 0, else -1 (y = 0 goes -1). A branch per
    // iteration costs fewer instructions than a sign-mask form on Cortex-M.
    const int32_t xs = Asr(xi, i);
    const int32_t ys = Asr(yi, i);
    if (yi > 0) {
      xi += ys;
      yi -= xs;
      z += kAtanTable[i];
    } else {
      xi -= ys;
      yi += xs;
      z -= kAtanTable[i];
    }
  }
  x_ = xi;
  y_ = yi;
  z_ = z;
  if (iterations > done_) done_ = iterations;
}

uint32_t Atan2Cordic::bound_lsb() const {
  // Each remaining iteration adds +-kAtanTable[i] to z and nothing else: the sum of the
  // remaining entries bounds the distance to the finished angle (exactly, no rounding).
  return kAtanTail[done_];
}

BinaryAngle Atan2(int32_t y, int32_t x) {
  Atan2Cordic c(y, x);
  c.RunTo(kCordicIterations);
  return c.angle();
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
  xi = Clamp(xi, -kOne, kOne);
  yi = Clamp(yi, -kOne, kOne);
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
    for (int64_t& c : w) c = DivPow2(c, msb - 29);  // = c / 2^(msb - 29), no library call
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
