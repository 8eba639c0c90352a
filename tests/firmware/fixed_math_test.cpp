// SPDX-License-Identifier: MIT
// sqrt, inverse sqrt, atan2, sin/cos against double precision over their whole domain
// (dense sweeps plus exhaustive edges), and against libfixmath (Q16.16) as a second oracle.
#include "felis/fw/fixed_math.hpp"

#include <gtest/gtest.h>
#include <libfixmath/fixmath.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace felis::fw {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwo32 = 4294967296.0;

// Signed difference of two binary angles in LSB, wrapped.
int64_t AngleDiffLsb(BinaryAngle a, double ref_rad) {
  const double ref_turns = ref_rad / (2 * kPi);
  double ref_lsb = std::fmod(ref_turns * kTwo32, kTwo32);
  if (ref_lsb < 0) ref_lsb += kTwo32;
  double d = static_cast<double>(a.raw()) - ref_lsb;
  if (d > kTwo32 / 2) d -= kTwo32;
  if (d < -kTwo32 / 2) d += kTwo32;
  return static_cast<int64_t>(std::llround(d));
}

TEST(FixedMathTest, Isqrt64IsExactFloor) {
  const uint64_t edges[] = {0,
                            1,
                            2,
                            3,
                            4,
                            15,
                            16,
                            17,
                            UINT32_MAX,
                            uint64_t{1} << 32,
                            (uint64_t{1} << 62) - 1,
                            uint64_t{1} << 62,
                            UINT64_MAX,
                            uint64_t{UINT32_MAX} * UINT32_MAX,
                            uint64_t{UINT32_MAX} * UINT32_MAX - 1};
  auto check = [](uint64_t x) {
    const unsigned __int128 r = Isqrt64(x);
    ASSERT_LE(r * r, x) << x;
    ASSERT_GT((r + 1) * (r + 1), x) << x;
  };
  for (const uint64_t x : edges) check(x);
  for (uint64_t x = 0; x < (1u << 20); ++x) check(x);  // exhaustive over small values
  std::mt19937_64 rng(4);
  for (int i = 0; i < 300000; ++i) check(rng() >> (rng() % 64));
}

TEST(FixedMathTest, SqrtWithinOneLsb) {
  // Every 97th Q16 value plus the ends: |err| <= 0.5 LSB + the rounding (1 LSB).
  for (int64_t raw = 0; raw <= INT32_MAX; raw += 97) {
    const double ref = std::sqrt(static_cast<double>(raw) / 65536.0) * 65536.0;
    ASSERT_LE(std::fabs(Sqrt(Q16::FromRaw(static_cast<int32_t>(raw))).raw() - ref), 0.5 + 1e-6)
        << raw;
  }
  EXPECT_EQ(Sqrt(Q16::Max()).raw(), static_cast<int32_t>(std::lround(std::sqrt(32768.0) * 65536)));
  EXPECT_EQ(Sqrt(Q16::FromRaw(-5)).raw(), 0);
  EXPECT_EQ(Sqrt(Q30::FromRaw(1 << 30)).raw(), 1 << 30);
}

TEST(FixedMathTest, InvSqrtWithinBound) {
  // Q30 1/sqrt(x) for x where the result fits: x >= 0.25 (result <= 2).
  for (int64_t raw = 1 << 28; raw <= INT32_MAX; raw += 1013) {
    const double ref = 1.0 / std::sqrt(static_cast<double>(raw) / kTwo32 * 4.0) * (1 << 30);
    const double got = InvSqrt(Q30::FromRaw(static_cast<int32_t>(raw))).raw();
    const double bound = (ref >= INT32_MAX) ? 1.0 : 1.0 + ref * std::ldexp(1.0, -29);
    ASSERT_LE(std::fabs(got - std::fmin(ref, INT32_MAX)), bound) << raw;
  }
  EXPECT_EQ(InvSqrt(Q30::FromRaw(0)).raw(), INT32_MAX);  // no division by zero
  EXPECT_EQ(InvSqrt(Q30::FromRaw(1)).raw(), INT32_MAX);  // saturated
  EXPECT_EQ(InvSqrtRaw(0, 0, 30), INT32_MAX);
  // Whole uint64 domain, mixed formats: 1 / sqrt(x) in Q16 for integer x.
  std::mt19937_64 rng(5);
  for (int i = 0; i < 300000; ++i) {
    const uint64_t x = (rng() >> (rng() % 64)) | 1;
    const double ref = 65536.0 / std::sqrt(static_cast<double>(x));
    const double got = InvSqrtRaw(x, 0, 16);
    ASSERT_LE(std::fabs(got - ref), 1.0 + ref * std::ldexp(1.0, -29)) << x;
  }
}

TEST(FixedMathTest, Atan2WithinBoundOverTheCircleAndScales) {
  int64_t worst = 0;
  // 2^16 directions at radii from 1 to 2^31 (the whole int32 domain's scales).
  for (int k = 0; k < 65536; ++k) {
    const double ang = 2 * kPi * k / 65536.0 + 1e-3;
    for (const double r : {3.0e1, 1.0e3, 3.3e4, 1.0e6, 4.0e7, 2.0e9}) {
      const int32_t x = static_cast<int32_t>(std::lround(r * std::cos(ang)));
      const int32_t y = static_cast<int32_t>(std::lround(r * std::sin(ang)));
      const int64_t e = AngleDiffLsb(Atan2(y, x), std::atan2(y, x));
      worst = std::max(worst, e < 0 ? -e : e);
      ASSERT_LE(e < 0 ? -e : e, kAtan2MaxErrorLsb) << x << "," << y;
    }
  }
  // Axes, the int32 extremes and (0, 0).
  EXPECT_EQ(Atan2(0, 0).raw(), 0u);
  EXPECT_LE(std::llabs(AngleDiffLsb(Atan2(0, 1), 0)), kAtan2MaxErrorLsb);
  EXPECT_LE(std::llabs(AngleDiffLsb(Atan2(INT32_MIN, 0), -kPi / 2)), kAtan2MaxErrorLsb);
  EXPECT_LE(std::llabs(AngleDiffLsb(Atan2(0, INT32_MIN), kPi)), kAtan2MaxErrorLsb);
  EXPECT_LE(std::llabs(AngleDiffLsb(Atan2(INT32_MIN, INT32_MIN), -3 * kPi / 4)), kAtan2MaxErrorLsb);
  EXPECT_LE(std::llabs(AngleDiffLsb(Atan2(INT32_MAX, INT32_MIN), 3 * kPi / 4)), kAtan2MaxErrorLsb);
  EXPECT_LE(std::llabs(AngleDiffLsb(Atan2(-1, -1), -3 * kPi / 4)), kAtan2MaxErrorLsb);
  // Exhaustive over a small integer square (every direction a tiny vector can take).
  for (int y = -64; y <= 64; ++y) {
    for (int x = -64; x <= 64; ++x) {
      if (x == 0 && y == 0) continue;
      ASSERT_LE(std::llabs(AngleDiffLsb(Atan2(y, x), std::atan2(y, x))), kAtan2MaxErrorLsb);
    }
  }
  RecordProperty("atan2_worst_lsb", static_cast<int>(worst));
}

TEST(FixedMathTest, SinCosWithinBoundOverEveryAngleStep) {
  int64_t worst = 0;
  for (uint64_t a = 0; a < (uint64_t{1} << 32); a += 4093) {  // ~1.05e6 angles, all octants
    const SinCosQ30 sc = SinCos(BinaryAngle::FromRaw(static_cast<uint32_t>(a)));
    const double rad = static_cast<double>(a) / kTwo32 * 2 * kPi;
    const double es = sc.sin.raw() - std::sin(rad) * (1 << 30);
    const double ec = sc.cos.raw() - std::cos(rad) * (1 << 30);
    const int64_t e = std::llround(std::fmax(std::fabs(es), std::fabs(ec)));
    worst = std::max(worst, e);
    ASSERT_LE(e, kSinCosMaxErrorLsb) << a;
  }
  for (const uint32_t a : {0u, 1u << 30, 1u << 31, 3u << 30, 0xFFFFFFFFu, 0x40000001u}) {
    const SinCosQ30 sc = SinCos(BinaryAngle::FromRaw(a));
    const double rad = static_cast<double>(a) / kTwo32 * 2 * kPi;
    EXPECT_LE(std::fabs(sc.sin.raw() - std::sin(rad) * (1 << 30)), kSinCosMaxErrorLsb);
    EXPECT_LE(std::fabs(sc.cos.raw() - std::cos(rad) * (1 << 30)), kSinCosMaxErrorLsb);
  }
  RecordProperty("sincos_worst_lsb", static_cast<int>(worst));
}

TEST(FixedMathTest, Normalize3GivesUnitVectorsAndRefusesZero) {
  const int32_t zero[3] = {0, 0, 0};
  Q30 out[3];
  EXPECT_FALSE(Normalize3(zero, out));
  EXPECT_EQ(out[0].raw(), 0);
  std::mt19937_64 rng(6);
  for (int i = 0; i < 100000; ++i) {
    const int sh = static_cast<int>(rng() % 32);
    const int32_t v[3] = {static_cast<int32_t>(rng()) >> sh, static_cast<int32_t>(rng()) >> sh,
                          static_cast<int32_t>(rng()) >> sh};
    if (v[0] == 0 && v[1] == 0 && v[2] == 0) continue;
    ASSERT_TRUE(Normalize3(v, out));
    const double n = std::sqrt(static_cast<double>(v[0]) * v[0] + static_cast<double>(v[1]) * v[1] +
                               static_cast<double>(v[2]) * v[2]);
    for (int k = 0; k < 3; ++k) {
      // Pre-scaling keeps 29 bits; a vector with few bits is exact up to the rounding.
      ASSERT_LE(std::fabs(out[k].raw() - v[k] / n * (1 << 30)), 4.0) << i;
    }
  }
  const int32_t ext[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  ASSERT_TRUE(Normalize3(ext, out));
  EXPECT_NEAR(out[0].raw(), -(1 << 30) / std::sqrt(3.0), 4.0);
}

// libfixmath as a second oracle, in Q16.16: at every point our result lies within
// libfixmath's own distance from the exact value plus our bound (one Q16 LSB after the
// conversion), i.e. the two implementations agree up to libfixmath's approximation error.
TEST(FixedMathTest, AgreesWithLibfixmath) {
  for (int k = -4096; k <= 4096; ++k) {
    const fix16_t fx = fix16_from_dbl(kPi * k / 4096.0);
    const double rad = fix16_to_dbl(fx);  // the exact angle both implementations see
    const BinaryAngle a = BinaryAngle::FromRaw(static_cast<uint32_t>(
        static_cast<int64_t>(std::llround(rad / (2 * kPi) * kTwo32)) & 0xFFFFFFFF));
    const SinCosQ30 sc = SinCos(a);
    const double exact_s = std::sin(rad) * 65536, exact_c = std::cos(rad) * 65536;
    ASSERT_LE(std::fabs(sc.sin.Convert<16>().raw() - fix16_sin(fx)),
              std::fabs(fix16_sin(fx) - exact_s) + 1.0)
        << k;
    ASSERT_LE(std::fabs(sc.cos.Convert<16>().raw() - fix16_cos(fx)),
              std::fabs(fix16_cos(fx) - exact_c) + 1.0)
        << k;
  }
  for (int k = 0; k < 4096; ++k) {
    const double ang = 2 * kPi * k / 4096.0 - kPi + 1e-4;
    const fix16_t fy = fix16_from_dbl(std::sin(ang)), fx = fix16_from_dbl(std::cos(ang));
    const double exact = std::atan2(static_cast<double>(fy), static_cast<double>(fx));
    const double ours = Atan2(fy, fx).Signed() / kTwo32 * 2 * kPi;  // same integer inputs
    const double theirs = fix16_to_dbl(fix16_atan2(fy, fx));
    auto wrap = [](double d) { return std::fabs(std::remainder(d, 2 * kPi)); };
    ASSERT_LE(wrap(ours - theirs), wrap(theirs - exact) + 2.0 / 65536) << k;
  }
  for (int32_t raw = 0; raw < INT32_MAX - 40000; raw += 40009) {
    // Both round sqrt to the nearest Q16 value.
    ASSERT_LE(std::abs(Sqrt(Q16::FromRaw(raw)).raw() - fix16_sqrt(raw)), 1) << raw;
  }
}

}  // namespace
}  // namespace felis::fw
