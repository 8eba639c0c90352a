// SPDX-License-Identifier: MIT
// Device faults (felis/sim/faults.hpp): the spec, its errors, the loss draw, the latency in
// ticks. What the firmware does with them: test_bus_loop.cpp.
#include <gtest/gtest.h>

#include "felis/can/ids.hpp"
#include "felis/sim/faults.hpp"

namespace felis::sim {
namespace {

TEST(FaultSpec, ParsesEveryItemAndRoundTrips) {
  const FaultSchedule f = ParseFaultSpec("servo2@0.25,imu@release,loss=0.05,latency=2.5");
  EXPECT_FALSE(f.of(FaultDevice::kServo1).on);
  EXPECT_TRUE(f.of(FaultDevice::kServo2).on);
  EXPECT_EQ(f.of(FaultDevice::kServo2).at_s, 0.25);
  EXPECT_TRUE(f.of(FaultDevice::kImu).at_release);
  EXPECT_EQ(f.frame_loss, 0.05);
  EXPECT_EQ(f.latency_ms, 2.5);
  EXPECT_EQ(FaultSpecText(f), "servo2@0.25,imu@release,loss=0.05,latency=2.5");
  EXPECT_EQ(FaultSpecText(ParseFaultSpec(FaultSpecText(f))), FaultSpecText(f));
  EXPECT_FALSE(ParseFaultSpec("none").Any());
  EXPECT_EQ(FaultSpecText(ParseFaultSpec("none")), "none");
  const FaultSchedule from0 = ParseFaultSpec("servo1");
  EXPECT_TRUE(from0.Silenced(FaultDevice::kServo1, 0.0, 0.3));
  EXPECT_FALSE(from0.Silenced(FaultDevice::kServo2, 1.0, 0.3));
  const FaultSchedule rel = ParseFaultSpec("imu@release");
  EXPECT_FALSE(rel.Silenced(FaultDevice::kImu, 0.2999, 0.3));
  EXPECT_TRUE(rel.Silenced(FaultDevice::kImu, 0.3, 0.3));
}

TEST(FaultSpec, RefusesBadInputNamingTheItem) {
  const struct {
    const char* spec;
    const char* says;
  } bad[] = {{"", "empty"},
             {"servo3@0.1", "'servo3@0.1': unknown item"},
             {"loss=1", "'loss=1': must be in [0, 0.99]"},
             {"loss=-0.1", "'-0.1' is not a number"},
             {"loss=nan", "'nan' is not a number"},
             {"loss=0x1", "'0x1' is not a number"},
             {"loss=", "'' is not a number"},
             {"latency=1e999", "is not a number"},
             {"latency=2000", "must be in [0, 1000]"},
             {"imu@", "'' is not a number"},
             {"imu@61", "must be in [0, 60]"},
             {"servo1@0.1,servo1@0.2", "servo1 given twice"},
             {"loss=0.1,loss=0.2", "loss given twice"},
             {"jitter=3", "unknown key"},
             {"loss=0.1,", "an empty item"},
             {"none,loss=0.1", "none cannot be combined"}};
  for (const auto& b : bad) {
    try {
      ParseFaultSpec(b.spec);
      ADD_FAILURE() << "accepted '" << b.spec << "'";
    } catch (const FaultSpecError& e) {
      EXPECT_NE(std::string(e.what()).find(b.says), std::string::npos)
          << b.spec << ": " << e.what();
    }
  }
}

TEST(FaultSpec, LossDrawHasItsFractionAndIsAFunctionOfItsArguments) {
  constexpr int kDraws = 200000;
  int lost = 0;
  for (int i = 0; i < kDraws; ++i) lost += FrameLost(0.05, 7, can::kImuAccelId, i) ? 1 : 0;
  // Binomial: sigma = sqrt(0.05 * 0.95 / 200000) = 0.00049; 5 sigma either side.
  EXPECT_NEAR(lost / static_cast<double>(kDraws), 0.05, 5 * 0.00049);
  EXPECT_EQ(FrameLost(0.05, 7, can::kImuAccelId, 123), FrameLost(0.05, 7, can::kImuAccelId, 123));
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    differ += FrameLost(0.5, 7, can::kImuAccelId, i) != FrameLost(0.5, 8, can::kImuAccelId, i);
  }
  EXPECT_GT(differ, 400);  // another seed, other frames (about half of them at 0.5)
  EXPECT_FALSE(FrameLost(0.0, 7, can::kImuAccelId, 0));
  EXPECT_EQ(LatencyTicks(ParseFaultSpec("latency=2.5"), 1000), 3u);
  EXPECT_EQ(LatencyTicks(ParseFaultSpec("latency=3"), 1000), 3u);
  EXPECT_EQ(LatencyTicks(ParseFaultSpec("none"), 1000), 0u);
}

}  // namespace
}  // namespace felis::sim
