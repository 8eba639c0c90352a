// SPDX-License-Identifier: MIT
// The progress line's rate: steady work is reported exactly, and after a change of load the
// rate follows the new load rather than the whole run's mean.
#include "recent_rate.hpp"

#include <gtest/gtest.h>

namespace felis::tools {
namespace {

constexpr double kTimeConstantS = 300.0;

TEST(RecentRate, SteadyWorkGivesItsRate) {
  RecentRate rate(kTimeConstantS);
  EXPECT_EQ(rate.PerSecond(), 0.0);
  for (int i = 0; i < 100; ++i) {  // 2 items/s for 50 s
    rate.Add(0.5, 1.0);
  }
  EXPECT_NEAR(rate.PerSecond(), 2.0, 1e-12);
}

TEST(RecentRate, YoungRunGetsItsMeanSinceTheStart) {
  // 10 items in 5 s, then 5 s with none: far younger than the time constant, so about the mean
  // of 1 item/s (the older half decays by exp(-5/300), under 2 %).
  RecentRate rate(kTimeConstantS);
  for (int i = 0; i < 10; ++i) {
    rate.Add(0.5, 1.0);
  }
  rate.Add(5.0, 0.0);
  EXPECT_NEAR(rate.PerSecond(), 1.0, 0.02);
}

TEST(RecentRate, FollowsAChangeOfLoad) {
  // A slow item every 16 s for 20 min (a rollout drop on a shared core), then one every 8 s for
  // five time constants: the whole run's mean would be about 0.1 item/s; the recent rate is the
  // new 0.125 within exp(-5) of the old.
  RecentRate rate(kTimeConstantS);
  for (int i = 0; i < 75; ++i) {
    rate.Add(16.0, 1.0);
  }
  EXPECT_NEAR(rate.PerSecond(), 1.0 / 16.0, 1e-12);
  for (int i = 0; i < static_cast<int>(5 * kTimeConstantS / 8); ++i) {
    rate.Add(8.0, 1.0);
  }
  EXPECT_NEAR(rate.PerSecond(), 0.125, 0.125 * 0.01);
}

}  // namespace
}  // namespace felis::tools
