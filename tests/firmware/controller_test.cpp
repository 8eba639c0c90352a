// SPDX-License-Identifier: MIT
// The controller: phases, rate dividers, policy lookup, faults and their safe output.
#include "felis/fw/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "synthetic_table.hpp"

namespace felis::fw {
namespace {

// A scripted robot: upside down and still while held, then free fall, then impact.
class Rig {
 public:
  explicit Rig(const std::vector<uint8_t>& table) : table_(table), c_(DefaultControllerConfig()) {
    EXPECT_EQ(c_.Start(table_.data(), table_.size()), QTableError::kOk);
  }
  TickOutputs Tick(int16_t az, bool imu = true, bool servo = true) {
    TickInputs in;
    in.now_us = t_us_;
    in.imu_fresh = imu;
    in.imu.timestamp_us = t_us_;
    in.imu.accel_raw[2] = az;
    for (int s = 0; s < kNumServos; ++s) {
      in.servo_fresh[s] = servo;
      in.servo[s].angle = fb_angle_[s];
      in.servo[s].timestamp_us = t_us_;
    }
    t_us_ += 1000;
    return c_.Step(in);
  }
  Controller& c() { return c_; }
  BinaryAngle fb_angle_[kNumServos];

 private:
  std::vector<uint8_t> table_;
  Controller c_;
  uint32_t t_us_ = 5000;
};

constexpr int16_t kHeldAz = -512;  // upside down at g/4
constexpr int16_t kImpactAz = 20000;

TEST(ControllerTest, WithoutAValidTableItIsInFaultWithSafeOutput) {
  Controller c(DefaultControllerConfig());
  const TickOutputs out = c.Step(TickInputs{});
  EXPECT_EQ(out.telemetry.phase, Phase::kFault);
  EXPECT_TRUE(out.telemetry.flags & flags::kBadTable);
  EXPECT_TRUE(out.servo_update);
  for (const ServoCommand& cmd : out.cmd) {
    EXPECT_EQ(cmd.velocity_rad_s.raw(), 0);
    EXPECT_FALSE(cmd.enabled);
  }
  auto table = test::ConstantPaperTable(3);
  table[100] ^= 0x10;
  EXPECT_EQ(c.Start(table.data(), table.size()), QTableError::kBadCrc);
  EXPECT_EQ(c.Step(TickInputs{}).telemetry.phase, Phase::kFault);
}

TEST(ControllerTest, HeldPdHoldsNeutralEveryServoPeriod) {
  Rig rig(test::ConstantPaperTable(7));
  rig.fb_angle_[0] = BinaryAngle::FromDegrees(10);
  rig.fb_angle_[1] = BinaryAngle::FromDegrees(-2);
  for (int i = 0; i < 100; ++i) {
    const TickOutputs out = rig.Tick(kHeldAz);
    ASSERT_EQ(out.telemetry.phase, Phase::kHeld);
    ASSERT_EQ(out.servo_update, i % 20 == 0) << i;
    EXPECT_TRUE(out.cmd[0].enabled);
    EXPECT_EQ(out.cmd[0].target, BinaryAngle::FromDegrees(0));
    // u = 18 * (0 - 10 deg) = -3.1416 rad/s; servo 2: 18 * 2 deg = 0.6283 rad/s.
    EXPECT_NEAR(out.cmd[0].velocity_rad_s.raw(), -3.14159265 * 65536, 1.0);
    EXPECT_NEAR(out.cmd[1].velocity_rad_s.raw(), 0.62831853 * 65536, 1.0);
  }
  EXPECT_TRUE(rig.c().estimator().initialized());
  EXPECT_TRUE(rig.c().estimator().bias_calibrated());
}

TEST(ControllerTest, ReleasePolicyAndImpact) {
  Rig rig(test::ConstantPaperTable(7));  // 7 = servo 1 level 1 (-45), servo 2 level 2 (0)
  for (int i = 0; i < 300; ++i) rig.Tick(kHeldAz);
  // Free fall: the third sample in a row below 0.3 g_local is the release.
  EXPECT_EQ(rig.Tick(0).telemetry.phase, Phase::kHeld);
  EXPECT_EQ(rig.Tick(0).telemetry.phase, Phase::kHeld);
  TickOutputs out = rig.Tick(0);
  ASSERT_EQ(out.telemetry.phase, Phase::kFalling);
  EXPECT_EQ(rig.c().release_tick(), 302u);
  // The policy acts at release and the PD update follows at once.
  EXPECT_TRUE(out.servo_update);
  EXPECT_EQ(out.telemetry.action, 7);
  EXPECT_EQ(out.cmd[0].target, BinaryAngle::FromDegrees(-45));
  EXPECT_EQ(out.cmd[1].target, BinaryAngle::FromDegrees(0));
  // Upside down and level: psi bin 0 (180 wraps to -180), theta bin 16.
  EXPECT_EQ(out.telemetry.state_index, 16u);
  // Servo updates every 20 ticks from release; an impact inside the blanking time is
  // ignored, a spike afterwards lands.
  for (int k = 1; k < 20; ++k) {
    out = rig.Tick(k == 5 ? kImpactAz : 0);
    ASSERT_FALSE(out.servo_update) << k;
    ASSERT_EQ(out.telemetry.phase, Phase::kFalling) << k;
  }
  EXPECT_TRUE(rig.Tick(0).servo_update);
  for (int k = 21; k < 150; ++k) rig.Tick(0);
  out = rig.Tick(kImpactAz);
  EXPECT_EQ(out.telemetry.phase, Phase::kLanded);
  EXPECT_EQ(rig.c().impact_tick(), 302u + 150);
  EXPECT_TRUE(out.servo_update);  // the landed phase's servo clock starts at impact
  EXPECT_EQ(out.cmd[0].target, BinaryAngle::FromDegrees(-45));  // holds the last targets
}

TEST(ControllerTest, PolicyLooksUpTheArgmaxOfTheCurrentState) {
  const auto table = test::SyntheticPaperTable(3, kValueInt16);
  QTable t;
  ASSERT_EQ(ParseQTable(table.data(), table.size(), &t), QTableError::kOk);
  Rig rig(table);
  for (int i = 0; i < 300; ++i) rig.Tick(kHeldAz);
  int policy_ticks = 0;
  for (int k = 0; k < 320; ++k) {
    const TickOutputs out = rig.Tick(0);
    if (out.telemetry.phase != Phase::kFalling) continue;
    const uint32_t since = out.telemetry.tick - rig.c().release_tick();
    if (since % 100 == 0) {
      ++policy_ticks;
      EXPECT_EQ(out.telemetry.action, ArgmaxAction(t, out.telemetry.state_index));
      EXPECT_EQ(out.cmd[0].target, ActionTarget(t, out.telemetry.action, 0));
      EXPECT_EQ(out.cmd[1].target, ActionTarget(t, out.telemetry.action, 1));
    }
  }
  EXPECT_EQ(policy_ticks, 4);  // release + 100, 200, 300
}

TEST(ControllerTest, StaleImuIsALatchedFaultWithSafeOutput) {
  Rig rig(test::ConstantPaperTable(7));
  for (int i = 0; i < 50; ++i) rig.Tick(kHeldAz);
  // 10 ms without a sample is tolerated, the 11th ms is a fault.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(rig.Tick(kHeldAz, false).telemetry.phase, Phase::kHeld);
  const TickOutputs out = rig.Tick(kHeldAz, false);
  EXPECT_EQ(out.telemetry.phase, Phase::kFault);
  EXPECT_TRUE(out.telemetry.flags & flags::kImuStale);
  for (const ServoCommand& cmd : out.cmd) {
    EXPECT_EQ(cmd.velocity_rad_s.raw(), 0);
    EXPECT_FALSE(cmd.enabled);
  }
  // Fresh data again does not clear a fault.
  for (int i = 0; i < 30; ++i) EXPECT_EQ(rig.Tick(kHeldAz).telemetry.phase, Phase::kFault);
}

TEST(ControllerTest, StaleServoFeedbackIsAFault) {
  Rig rig(test::ConstantPaperTable(7));
  for (int i = 0; i < 10; ++i) rig.Tick(kHeldAz);
  int ticks = 0;
  while (rig.Tick(kHeldAz, true, false).telemetry.phase != Phase::kFault && ticks < 1000) ++ticks;
  EXPECT_EQ(ticks, 100);  // timeout 100 ms (servo.command_timeout_s): the 101st ms faults
  EXPECT_TRUE(rig.Tick(kHeldAz).telemetry.flags & flags::kServoStale);
}

TEST(ControllerTest, NoReleaseBeforeTheAttitudeIsKnown) {
  Rig rig(test::ConstantPaperTable(7));
  for (int i = 0; i < 50; ++i) EXPECT_EQ(rig.Tick(0).telemetry.phase, Phase::kHeld);
  EXPECT_FALSE(rig.c().estimator().initialized());
}

TEST(ControllerTest, AFallThatNeverEndsLandsAtTheMaximumFallTime) {
  Rig rig(test::ConstantPaperTable(7));
  for (int i = 0; i < 10; ++i) rig.Tick(kHeldAz);
  for (int i = 0; i < 3; ++i) rig.Tick(0);
  ASSERT_EQ(rig.c().phase(), Phase::kFalling);
  int ticks = 0;
  while (rig.Tick(0).telemetry.phase == Phase::kFalling) ++ticks;
  EXPECT_EQ(ticks + 1, 5000);  // drop.max_fall_s = 5 s
}

}  // namespace
}  // namespace felis::fw

namespace felis::fw {
namespace {

// An extended state: psi, theta, servo-1 angle, roll rate. The controller reads
// every dimension the table declares; the action depends on the joint and rate bins.
TEST(ControllerTest, ExtendedStateReadsJointAndRateFeatures) {
  QTableSpec spec;
  spec.space = PaperStateSpace();
  spec.space.num_dims = 4;
  spec.space.dim[2] = StateDim{Feature::kJoint1, false, 2, -(1 << 30), 1u << 30};  // < 0 | >= 0 deg
  spec.space.dim[3] =
      StateDim{Feature::kRollRate, false, 2, -(1 << 30), 1u << 30};  // < 0 | >= 0 rad/s
  spec.value_type = kValueInt8;
  spec.num_levels = 5;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < 5; ++l)
      spec.levels_ba[s][l] = BinaryAngle::FromDegrees((l - 2) * 45).Signed();
  }
  const uint32_t states = NumStates(spec.space);
  ASSERT_EQ(states, 4096u);
  std::vector<int16_t> v(size_t{states} * 25, 0);
  for (uint32_t s = 0; s < states; ++s) v[s * 25 + (s % 4) * 5] = 1;  // action from the low bins
  std::vector<uint8_t> table(QTableBytes(spec));
  ASSERT_EQ(WriteQTable(spec, v.data(), v.size(), table.data(), table.size()), table.size());
  for (const int joint_sign : {-1, 1}) {
    for (const int16_t gyro_x : {int16_t{-1640}, int16_t{1640}}) {  // -100 / +100 dps roll
      Controller c(DefaultControllerConfig());
      ASSERT_EQ(c.Start(table.data(), table.size()), QTableError::kOk);
      TickInputs in;
      in.imu_fresh = in.servo_fresh[0] = in.servo_fresh[1] = true;
      in.servo[0].angle = BinaryAngle::FromDegrees(10 * joint_sign);
      TickOutputs out;
      for (uint32_t i = 0; i < 303; ++i) {
        in.now_us = in.imu.timestamp_us = in.servo[0].timestamp_us = in.servo[1].timestamp_us =
            i * 1000;
        const bool flying = i >= 300;
        in.imu.accel_raw[2] = flying ? 0 : -512;
        in.imu.gyro_raw[0] = flying ? gyro_x : 0;
        out = c.Step(in);
      }
      ASSERT_EQ(out.telemetry.phase, Phase::kFalling);
      const uint32_t low = (joint_sign > 0 ? 2u : 0u) + (gyro_x > 0 ? 1u : 0u);
      EXPECT_EQ(out.telemetry.state_index % 4, low);
      EXPECT_EQ(out.telemetry.action, low * 5);
    }
  }
}

// The decision feature counts policy decisions since the release (0 at the release): a table
// over it alone flies action k at decision k, and the last bin holds once the fall outlasts it.
TEST(ControllerTest, DecisionFeatureCountsPolicyPeriodsSinceRelease) {
  QTableSpec spec;
  spec.space.num_dims = 1;
  spec.space.dim[0] = StateDim{Feature::kDecision, false, 4, 0, 1};
  spec.value_type = kValueInt8;
  spec.num_levels = 5;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < 5; ++l)
      spec.levels_ba[s][l] = BinaryAngle::FromDegrees((l - 2) * 45).Signed();
  }
  ASSERT_EQ(NumStates(spec.space), 4u);
  std::vector<int16_t> v(4 * 25, 0);
  for (int s = 0; s < 4; ++s) v[s * 25 + 3 * s + 1] = 1;  // decision k flies action 3k + 1
  std::vector<uint8_t> table(QTableBytes(spec));
  ASSERT_EQ(WriteQTable(spec, v.data(), v.size(), table.data(), table.size()), table.size());
  Rig rig(table);
  for (int i = 0; i < 300; ++i) rig.Tick(kHeldAz);
  std::vector<int> actions;
  for (int k = 0; k < 602; ++k) {
    const TickOutputs out = rig.Tick(0);
    if (out.telemetry.phase != Phase::kFalling) continue;
    if ((out.telemetry.tick - rig.c().release_tick()) % 100 == 0) {
      EXPECT_EQ(out.telemetry.state_index, std::min<size_t>(actions.size(), 3u));
      actions.push_back(out.telemetry.action);
    }
  }
  EXPECT_EQ(actions, (std::vector<int>{1, 4, 7, 10, 10, 10}));
}

}  // namespace
}  // namespace felis::fw

namespace felis::fw {
namespace {

// The training seam (ActionSelector): it sees the state and the greedy action at each
// policy tick and its choice flies; an out-of-range choice is replaced by action 0.
class ScriptedSelector : public ActionSelector {
 public:
  uint16_t SelectAction(uint32_t state_index, uint16_t greedy) override {
    seen_state = state_index;
    seen_greedy = greedy;
    ++calls;
    return next;
  }
  uint32_t seen_state = 0;
  uint16_t seen_greedy = 0;
  uint16_t next = 0;
  int calls = 0;
};

TEST(ControllerTest, ActionSelectorChoosesAtPolicyTicks) {
  Rig rig(test::ConstantPaperTable(7));
  ScriptedSelector sel;
  sel.next = 24;
  rig.c().SetActionSelector(&sel);
  for (int i = 0; i < 300; ++i) rig.Tick(kHeldAz);
  EXPECT_EQ(sel.calls, 0);  // never while held
  TickOutputs out;
  for (int i = 0; i < 3; ++i) out = rig.Tick(0);
  ASSERT_EQ(out.telemetry.phase, Phase::kFalling);
  EXPECT_EQ(sel.calls, 1);
  EXPECT_EQ(sel.seen_greedy, 7);
  EXPECT_EQ(sel.seen_state, out.telemetry.state_index);
  EXPECT_EQ(out.telemetry.action, 24);
  EXPECT_EQ(out.cmd[0].target, BinaryAngle::FromDegrees(90));
  EXPECT_EQ(out.cmd[1].target, BinaryAngle::FromDegrees(90));
  sel.next = 25;  // not an action of this table
  for (int i = 0; i < 100; ++i) out = rig.Tick(0);
  EXPECT_EQ(sel.calls, 2);
  EXPECT_EQ(out.telemetry.action, 0);
}

}  // namespace
}  // namespace felis::fw
