// SPDX-License-Identifier: MIT
// Typed fixed point and binary angles: saturation at both ends, rounding, conversions.
#include "felis/fw/fixed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <type_traits>

#include "felis/fw/angle.hpp"

namespace felis::fw {
namespace {

// Mixing formats must not compile: no operator+ between Q16 and Q30.
template <class A, class B, class = void>
struct CanAdd : std::false_type {};
template <class A, class B>
struct CanAdd<A, B, std::void_t<decltype(std::declval<A>() + std::declval<B>())>> : std::true_type {
};
static_assert(CanAdd<Q16, Q16>::value);
static_assert(!CanAdd<Q16, Q30>::value);
static_assert(!CanAdd<Q16, int32_t>::value);
static_assert(!std::is_convertible_v<int32_t, Q16>);

int64_t Clamp32(int64_t v) {
  return v > INT32_MAX ? INT32_MAX : (v < INT32_MIN ? INT32_MIN : v);
}

// Reference rounding of v / 2^n: nearest, ties away from zero (exact in long double? no:
// done in integers with an independent formula).
int64_t RefRound(int64_t v, int n) {
  const int64_t d = int64_t{1} << n;
  const int64_t q = v / d;  // toward zero
  const int64_t r = v % d;  // same sign as v
  if (2 * (r < 0 ? -r : r) >= d) return v < 0 ? q - 1 : q + 1;
  return q;
}

TEST(FixedTest, AddSubSaturateAtBothEnds) {
  EXPECT_EQ((Q16::Max() + Q16::FromRaw(1)).raw(), INT32_MAX);
  EXPECT_EQ((Q16::Min() - Q16::FromRaw(1)).raw(), INT32_MIN);
  EXPECT_EQ((Q16::Min() + Q16::Min()).raw(), INT32_MIN);
  EXPECT_EQ((Q16::Max() - Q16::Min()).raw(), INT32_MAX);
  EXPECT_EQ((-Q16::Min()).raw(), INT32_MAX);
  EXPECT_EQ((Q16::FromInt(3) + Q16::FromInt(-5)).raw(), -2 * 65536);
}

TEST(FixedTest, AddSubMatchWideArithmeticOnRandomValues) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 200000; ++i) {
    const int32_t a = static_cast<int32_t>(rng());
    const int32_t b = static_cast<int32_t>(rng());
    EXPECT_EQ((Q20::FromRaw(a) + Q20::FromRaw(b)).raw(), Clamp32(int64_t{a} + b));
    EXPECT_EQ((Q20::FromRaw(a) - Q20::FromRaw(b)).raw(), Clamp32(int64_t{a} - b));
  }
}

TEST(FixedTest, MulRoundsToNearestAndSaturates) {
  // 1.5 * 2.5 = 3.75 exactly.
  EXPECT_EQ(Mul<16>(Q16::FromRatio(3, 2), Q16::FromRatio(5, 2)).raw(), 245760);
  // Smallest positive squared: 2^-32 rounds to 0 in Q16; -0.5 LSB ties away from zero.
  EXPECT_EQ(Mul<16>(Q16::FromRaw(1), Q16::FromRaw(1)).raw(), 0);
  EXPECT_EQ(Mul<0>(Q<1>::FromRaw(1), Q<1>::FromRaw(-2)).raw(), -1);  // -0.5 -> -1
  EXPECT_EQ(Mul<0>(Q<1>::FromRaw(1), Q<1>::FromRaw(2)).raw(), 1);    // +0.5 -> +1
  EXPECT_EQ(Mul<16>(Q16::Max(), Q16::Max()).raw(), INT32_MAX);
  EXPECT_EQ(Mul<16>(Q16::Min(), Q16::Max()).raw(), INT32_MIN);
  EXPECT_EQ(Mul<30>(Q30::Min(), Q30::Min()).raw(), INT32_MAX);  // (-2)^2 = 4 > max
  std::mt19937_64 rng(2);
  for (int i = 0; i < 200000; ++i) {
    const int32_t a = static_cast<int32_t>(rng());
    const int32_t b = static_cast<int32_t>(rng()) >> (rng() % 31);
    const int64_t p = int64_t{a} * b;
    EXPECT_EQ((Mul<20, 16, 30>(Q16::FromRaw(a), Q30::FromRaw(b))).raw(), Clamp32(RefRound(p, 26)));
  }
}

TEST(FixedTest, MulIntoFinerFormatShiftsWithSaturation) {
  // Q4 * Q4 -> Q12: exact product.
  EXPECT_EQ((Mul<12>(Q<4>::FromRaw(-7), Q<4>::FromRaw(9))).raw(), -63 * 16);
  EXPECT_EQ((Mul<31>(Q<0>::FromRaw(INT32_MAX), Q<0>::FromRaw(INT32_MAX))).raw(), INT32_MAX);
  EXPECT_EQ((Mul<31>(Q<0>::FromRaw(INT32_MIN), Q<0>::FromRaw(INT32_MAX))).raw(), INT32_MIN);
}

TEST(FixedTest, ConvertRoundsDownAndSaturatesUp) {
  EXPECT_EQ(Q30::FromRaw(1 << 13).Convert<16>().raw(), 1);      // 0.5 LSB -> 1
  EXPECT_EQ(Q30::FromRaw(-(1 << 13)).Convert<16>().raw(), -1);  // ties away from zero
  EXPECT_EQ(Q30::FromRaw((1 << 13) - 1).Convert<16>().raw(), 0);
  EXPECT_EQ(Q16::FromInt(2).Convert<30>().raw(), INT32_MAX);   // 2.0 > Q1.30 max
  EXPECT_EQ(Q16::FromInt(-2).Convert<30>().raw(), INT32_MIN);  // -2.0 is representable
  EXPECT_EQ(Q16::FromInt(-3).Convert<30>().raw(), INT32_MIN);
  EXPECT_EQ(Q16::FromRaw(12345).Convert<20>().raw(), 12345 * 16);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100000; ++i) {
    const int32_t a = static_cast<int32_t>(rng());
    EXPECT_EQ(Q30::FromRaw(a).Convert<20>().raw(), RefRound(a, 10));
    EXPECT_EQ(Q16::FromRaw(a).Convert<20>().raw(), Clamp32(int64_t{a} * 16));
  }
}

TEST(FixedTest, ShiftAndScaleSaturate) {
  EXPECT_EQ(Q16::FromRaw(3).Shift(-1).raw(), 2);  // 1.5 -> 2
  EXPECT_EQ(Q16::FromRaw(-3).Shift(-1).raw(), -2);
  EXPECT_EQ(Q16::FromRaw(1 << 30).Shift(1).raw(), INT32_MAX);
  EXPECT_EQ(Q16::FromRaw(-(1 << 30)).Shift(1).raw(), INT32_MIN);
  EXPECT_EQ(Q16::FromRaw(-(1 << 30)).Shift(2).raw(), INT32_MIN);
  EXPECT_EQ(Q16::FromRaw(1 << 20).Scale(4096).raw(), INT32_MAX);
  EXPECT_EQ(Q16::FromRaw(-5).Scale(7).raw(), -35);
}

TEST(FixedTest, FromRatioAndFromIntRound) {
  EXPECT_EQ(Q16::FromRatio(1, 3).raw(), 21845);    // 21845.33
  EXPECT_EQ(Q16::FromRatio(-2, 3).raw(), -43691);  // -43690.67
  EXPECT_EQ(Q16::FromInt(40000).raw(), INT32_MAX);
  EXPECT_EQ(Q16::FromInt(-32768).raw(), INT32_MIN);
}

TEST(BinaryAngleTest, WrapsAndConvertsSigned) {
  EXPECT_EQ(BinaryAngle::FromDegrees(180).Signed(), INT32_MIN);  // +180 == -180
  EXPECT_EQ(BinaryAngle::FromDegrees(-180).Signed(), INT32_MIN);
  EXPECT_EQ(BinaryAngle::FromDegrees(90).raw(), 1u << 30);
  EXPECT_EQ(BinaryAngle::FromDegrees(-90).Signed(), -(1 << 30));
  EXPECT_EQ(BinaryAngle::FromDegrees(450).Signed(), 1 << 30);
  // Multiples of 45 deg are exact binary angles, so the wrap is checked bit for bit.
  EXPECT_EQ((BinaryAngle::FromDegrees(135) + BinaryAngle::FromDegrees(90)).Signed(),
            BinaryAngle::FromDegrees(-135).Signed());
  EXPECT_EQ((BinaryAngle::FromDegrees(-135) - BinaryAngle::FromDegrees(135)).Signed(),
            BinaryAngle::FromDegrees(90).Signed());
  EXPECT_EQ(BinaryAngle::FromSigned(INT32_MIN).raw(), 0x80000000u);
  EXPECT_EQ(BinaryAngle::FromSigned(-1).raw(), 0xFFFFFFFFu);
  for (int64_t s = INT32_MIN; s <= INT32_MAX; s += 65537 * 3) {
    EXPECT_EQ(BinaryAngle::FromSigned(static_cast<int32_t>(s)).Signed(), s);
  }
  EXPECT_EQ(BinaryAngle::FromDegrees(180).HalfSigned().Signed(), -(1 << 30));
  EXPECT_EQ(BinaryAngle::FromDegrees(90).HalfSigned().Signed(), 1 << 29);
}

}  // namespace
}  // namespace felis::fw
