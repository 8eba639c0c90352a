// SPDX-License-Identifier: MIT
// The generated constants (firmware/gen/gen_constants.py from config/robot.json) against
// the same quantities computed here in double precision from the values the JSON holds.
#include "felis/fw/robot_constants.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

namespace felis::fw::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A tiny lookup of "key": number in the JSON text (the firmware has no JSON parser; the
// test must not share the generator's code).
double JsonNumber(const std::string& key) {
  std::ifstream f(FELIS_ROBOT_JSON);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
  const size_t k = text.find("\"" + key + "\"");
  EXPECT_NE(k, std::string::npos) << key;
  return std::stod(text.substr(text.find(':', k) + 1));
}

TEST(ConstantsTest, MatchTheRobotFile) {
  const double rate = JsonNumber("rate_hz");
  EXPECT_EQ(kImuRateHz, static_cast<uint32_t>(rate));
  EXPECT_EQ(kImuPeriodUs, static_cast<uint32_t>(std::lround(1e6 / rate)));
  const double gyro = JsonNumber("gyro_lsb_per_dps");
  EXPECT_NEAR(kGyroRadSPerCountQ36, kPi / 180 / gyro * std::ldexp(1.0, 36), 0.5);
  const double g_counts = JsonNumber("gravity_m_s2") / 9.80665 * JsonNumber("accel_lsb_per_g");
  EXPECT_NEAR(kLocalGravityCountsQ8, g_counts * 256, 0.5);
  EXPECT_EQ(kServoPeriodTicks, std::lround(JsonNumber("servo_dt_s") * rate));
  EXPECT_EQ(kPolicyPeriodTicks, std::lround(JsonNumber("policy_dt_s") * rate));
  EXPECT_NEAR(static_cast<double>(kKpRadSPerBaQ48), JsonNumber("kp_per_s") * 2 * kPi * 65536, 0.5);
  EXPECT_NEAR(static_cast<double>(kKdQ32), JsonNumber("kd") * std::ldexp(1.0, 32), 0.5);
  EXPECT_NEAR(kServoSpeedLimitRadSQ16, JsonNumber("speed_limit_rad_s") * 65536, 0.5);
  EXPECT_NEAR(static_cast<double>(kHalfPeriodQ41), 0.5 / rate * std::ldexp(1.0, 41), 0.5);
  EXPECT_EQ(kNumActionLevels, 5);
  for (int i = 0; i < kNumActionLevels; ++i) {
    EXPECT_EQ(kActionLevelsBa[i],
              static_cast<int32_t>(std::lround((i - 2) * 45.0 / 360 * 4294967296.0)));
  }
}

}  // namespace
}  // namespace felis::fw::robot
