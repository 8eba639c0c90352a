// SPDX-License-Identifier: MIT
// The PD driver against the double-precision law u = Kp (target - angle) - Kd omega,
// saturated at the speed limit: within one Q16 LSB everywhere.
#include "felis/fw/pd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "felis/fw/controller.hpp"

namespace felis::fw {
namespace {

constexpr double kPi = 3.14159265358979323846;

double RefLaw(double target_rad, double angle_rad, double omega, double limit) {
  double err = std::remainder(target_rad - angle_rad, 2 * kPi);
  const double u = 18.0 * err - 0.1 * omega;
  return std::fmax(-limit, std::fmin(limit, u));
}

TEST(PdTest, MatchesTheDoubleLawWithinOneLsb) {
  const PdGains g = DefaultControllerConfig().pd;
  const double limit = 10.47;
  std::mt19937_64 rng(7);
  double worst = 0;
  for (int i = 0; i < 1000000; ++i) {
    // Mostly the unsaturated region (|err| < 0.6 rad), some everywhere.
    const uint32_t t = static_cast<uint32_t>(rng());
    const uint32_t spread = (i % 4 == 0) ? 0xFFFFFFFFu : (1u << 27);
    const uint32_t a = t + static_cast<uint32_t>(rng() % spread) - spread / 2;
    const int32_t w = static_cast<int32_t>(rng() % (80 << 16)) - (40 << 16);
    const Q16 u = PdCommand(g, BinaryAngle::FromRaw(t), BinaryAngle::FromRaw(a), Q16::FromRaw(w));
    const double tr = BinaryAngle::FromRaw(t).Signed() * (2 * kPi) / 4294967296.0;
    const double ar = BinaryAngle::FromRaw(a).Signed() * (2 * kPi) / 4294967296.0;
    const double ref = RefLaw(tr, ar, w / 65536.0, limit) * 65536.0;
    const double e = std::fabs(u.raw() - ref);
    worst = std::fmax(worst, e);
    ASSERT_LE(e, 1.0) << t << " " << a << " " << w;
  }
  RecordProperty("pd_worst_lsb_x1000", static_cast<int>(worst * 1000));
}

TEST(PdTest, SaturatesAndHandlesExtremes) {
  const PdGains g = DefaultControllerConfig().pd;
  const int32_t lim = g.limit_rad_s.raw();
  EXPECT_EQ(lim, static_cast<int32_t>(std::lround(10.47 * 65536)));
  EXPECT_EQ(PdCommand(g, BinaryAngle::FromDegrees(90), BinaryAngle::FromDegrees(0), Q16()).raw(),
            lim);
  EXPECT_EQ(PdCommand(g, BinaryAngle::FromDegrees(-90), BinaryAngle::FromDegrees(0), Q16()).raw(),
            -lim);
  EXPECT_EQ(PdCommand(g, BinaryAngle(), BinaryAngle(), Q16::Max()).raw(), -lim);
  EXPECT_EQ(PdCommand(g, BinaryAngle(), BinaryAngle(), Q16::Min()).raw(), lim);
  EXPECT_EQ(PdCommand(g, BinaryAngle(), BinaryAngle(), Q16()).raw(), 0);
  // 1 deg error, at rest: 18 * pi / 180 rad/s.
  EXPECT_NEAR(PdCommand(g, BinaryAngle::FromDegrees(1), BinaryAngle(), Q16()).raw(),
              18.0 * kPi / 180 * 65536, 1.0);
  // Across the +-180 wrap the error is the short way round.
  EXPECT_NEAR(
      PdCommand(g, BinaryAngle::FromDegrees(-179), BinaryAngle::FromDegrees(179), Q16()).raw(),
      18.0 * 2 * kPi / 180 * 65536, 1.0);
}

}  // namespace
}  // namespace felis::fw
