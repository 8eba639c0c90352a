// SPDX-License-Identifier: MIT
// The firmware behind its CAN board in process (bus_loop.hpp) under device faults.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "felis/can/messages.hpp"
#include "felis/sim/bus_loop.hpp"
#include "felis/sim/policy_file.hpp"

namespace felis::sim {
namespace {

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void ExpectSameFlight(const Flight& a, const Flight& b) {
  EXPECT_TRUE(SameBits(a.landing.psi_deg, b.landing.psi_deg))
      << a.landing.psi_deg << " vs " << b.landing.psi_deg;
  EXPECT_TRUE(SameBits(a.landing.theta_deg, b.landing.theta_deg));
  EXPECT_TRUE(SameBits(a.landing.tilt_deg, b.landing.tilt_deg));
  EXPECT_TRUE(SameBits(a.landing.fall_time_s, b.landing.fall_time_s));
  EXPECT_EQ(a.landing.first_contact_box, b.landing.first_contact_box);
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  for (size_t i = 0; i < a.decisions.size(); ++i) {
    EXPECT_EQ(a.decisions[i].state, b.decisions[i].state) << "decision " << i;
    EXPECT_EQ(a.decisions[i].action, b.decisions[i].action) << "decision " << i;
  }
}

RobotParams WithFaults(const std::string& spec) {
  RobotParams p = DefaultRobotParams();
  p.faults = ParseFaultSpec(spec);
  return p;
}

class BusLoop : public ::testing::Test {
 protected:
  const RobotParams nominal_ = DefaultRobotParams();
  const Policy policy_ = LoadPolicy("extended", nominal_);
};

TEST_F(BusLoop, WithoutFaultsLandsAsTheDirectLoopBitForBit) {
  for (const DropSetup& s :
       {DropSetup{180.0, 0.0, 1}, DropSetup{90.0, 10.0, 5}, DropSetup{-135.0, -10.0, 9}}) {
    const Flight direct = FlyClosedLoop(nominal_, s, policy_);
    const Flight bus = FlyOverBus(nominal_, s, policy_);
    ASSERT_FALSE(direct.bus.over_bus);
    ASSERT_TRUE(bus.bus.over_bus);
    ExpectSameFlight(direct, bus);
    EXPECT_EQ(bus.bus.frames_lost + bus.bus.frames_silenced, 0u);
    EXPECT_LT(bus.bus.board_fault_s, 0.0);  // no watchdog ever tripped
    EXPECT_EQ(bus.final_phase, fw::Phase::kLanded);
  }
}

TEST_F(BusLoop, ServoSilencedBeforeReleaseTripsTheWatchdogsAndHoldsTheServosSafe) {
  const Flight healthy = FlyClosedLoop(nominal_, {180.0, 0.0, 1}, policy_);
  ASSERT_TRUE(healthy.landing.on_feet);  // the comparison below can fail
  const Flight f = FlyClosedLoop(WithFaults("servo1@0"), {180.0, 0.0, 1}, policy_);
  ASSERT_TRUE(f.bus.over_bus);
  // The board's servo watchdog (60 ms, can_board.hpp) trips first, at the first tick after
  // 60 ms without a reply; the controller's own check (servo.command_timeout_s, 0.1 s)
  // latches its fault phase.
  EXPECT_EQ(f.bus.board_fault_flags & can::kFaultServo1Stale, can::kFaultServo1Stale);
  EXPECT_EQ(f.bus.board_fault_flags & can::kFaultServo2Stale, 0);
  EXPECT_GT(f.bus.board_fault_s, 0.060);
  EXPECT_LE(f.bus.board_fault_s, 0.062);
  EXPECT_GT(f.bus.controller_fault_s, nominal_.servo.command_timeout_s);
  EXPECT_LE(f.bus.controller_fault_s, nominal_.servo.command_timeout_s + 0.002);
  EXPECT_EQ(f.final_phase, fw::Phase::kFault);
  EXPECT_NE(f.bus.controller_flags & fw::flags::kServoStale, 0);
  EXPECT_FALSE(f.released);  // faulted in the held phase: no policy decision ever
  EXPECT_GT(f.bus.safe_commands, 0u);
  // Servos held safe from before the release: the robot falls as the unlearned one, on its back.
  EXPECT_TRUE(f.landing.landed);
  EXPECT_FALSE(f.landing.on_feet);
  EXPECT_GT(f.landing.tilt_deg, 150.0);
  EXPECT_GT(f.bus.frames_silenced, 800u);  // one reply per 1 ms tick through the fall
}

TEST_F(BusLoop, ImuSilencedAtReleaseFaultsWithinTheImuTimeout) {
  const Flight f = FlyClosedLoop(WithFaults("imu@release"), {180.0, 0.0, 1}, policy_);
  const double release_s = nominal_.drop.hold_s;
  EXPECT_EQ(f.bus.board_fault_flags & can::kFaultImuStale, can::kFaultImuStale);
  // 10 samples missed in a row (10 ms) on the board and in the controller.
  // The last sample is the one of plant time release - 1 ms; the board stamps a frame with the
  // step it arrives in (the SYNC before it), so the watchdog sees it 1 ms older still.
  EXPECT_GE(f.bus.board_fault_s, release_s + 0.008);
  EXPECT_LE(f.bus.board_fault_s, release_s + 0.011);
  EXPECT_GE(f.bus.controller_fault_s, release_s + 0.008);
  EXPECT_LE(f.bus.controller_fault_s, release_s + 0.011);
  EXPECT_EQ(f.final_phase, fw::Phase::kFault);
  EXPECT_NE(f.bus.controller_flags & fw::flags::kImuStale, 0);
  EXPECT_FALSE(f.released);  // the release is seen 3 samples into the fall, then no samples
}

TEST_F(BusLoop, FrameLossIsDeterministicChangesTheFlightAndLosesItsFraction) {
  const DropSetup s{180.0, 0.0, 3};
  const Flight clean = FlyClosedLoop(nominal_, s, policy_);
  const Flight a = FlyClosedLoop(WithFaults("loss=0.05"), s, policy_);
  const Flight b = FlyClosedLoop(WithFaults("loss=0.05"), s, policy_);
  ExpectSameFlight(a, b);
  EXPECT_EQ(a.bus.frames_lost, b.bus.frames_lost);
  const double total = static_cast<double>(a.bus.frames_sent + a.bus.frames_lost);
  // About 4 frames per 1 ms tick over ~1.2 s: sigma of the fraction about 0.003.
  EXPECT_NEAR(static_cast<double>(a.bus.frames_lost) / total, 0.05, 0.015);
  // The PD law ran on older feedback at some servo period: another flight. (Not every drop
  // changes: while a servo runs at its speed limit, or rests on its target within one
  // encoder count, one reply older gives the same command.)
  EXPECT_FALSE(SameBits(a.landing.psi_deg, clean.landing.psi_deg)) << a.landing.psi_deg;
  EXPECT_LT(a.bus.board_fault_s, 0.0);  // never 10 samples in a row lost
  EXPECT_EQ(a.final_phase, fw::Phase::kLanded);
  // Another seed loses other frames.
  const Flight c = FlyClosedLoop(WithFaults("loss=0.05"), {180.0, 0.0, 4}, policy_);
  EXPECT_NE(c.bus.frames_lost, a.bus.frames_lost);
}

TEST_F(BusLoop, LatencyDelaysEveryFrameWithoutTrippingAWatchdog) {
  const DropSetup s{180.0, 0.0, 1};
  const Flight clean = FlyClosedLoop(nominal_, s, policy_);
  const Flight late = FlyClosedLoop(WithFaults("latency=5"), s, policy_);
  EXPECT_LT(late.bus.board_fault_s, 0.0);
  EXPECT_EQ(late.final_phase, fw::Phase::kLanded);
  EXPECT_TRUE(late.released);
  EXPECT_FALSE(SameBits(late.landing.psi_deg, clean.landing.psi_deg));
  // The release is detected from samples 5 ticks old: the first decision comes 5 ms later.
  ASSERT_FALSE(late.decisions.empty());
  EXPECT_NEAR(late.decisions.front().time_s - clean.decisions.front().time_s, 0.005, 1e-9);
}

}  // namespace
}  // namespace felis::sim
