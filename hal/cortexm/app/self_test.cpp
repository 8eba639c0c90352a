// SPDX-License-Identifier: MIT
#include "self_test.hpp"

#include "felis/fw/controller.hpp"
#include "felis/fw/robot_constants.hpp"
#include "felis/hal/board.hpp"
#include "felis/hal/runner.hpp"

namespace felis::hal::cortexm {
namespace {

using fw::BinaryAngle;

// Scenario, in 1 kHz ticks (tick t happens at t ms; IMU timestamps are the same).
constexpr uint32_t kReleaseAt = 500;  // accel reads 0 from here (free fall)
constexpr uint32_t kRollFrom = 600;   // gyro x = 90 deg/s on [kRollFrom, kRollTo)
constexpr uint32_t kRollTo = 700;
constexpr uint32_t kImpactAt = 800;   // one saturated accel sample
constexpr uint32_t kImuStopAt = 850;  // no IMU samples from here
constexpr uint32_t kEnd = 900;
constexpr int16_t kRollRateCounts = 1476;  // 90 deg/s * 16.4 LSB/(deg/s)

// Held attitude: psi = 151.875 deg, theta = 16.875 deg, the centres of state bins 29 and 17
// of the paper's 11.25 deg bins (so estimator error below 5.6 deg cannot change the state).
// Binary angles: 151.875 / 360 * 2^32 and 16.875 / 360 * 2^32, both exact.
constexpr int32_t kPsi0Ba = 1811939328;
constexpr int32_t kTheta0Ba = 201326592;
// After 100 samples at 90 deg/s about body x: psi = 160.875 deg (theta unchanged, since
// R = Ry(-theta) Rx(psi) Rx(delta) = Ry(-theta) Rx(psi + delta)).
constexpr int32_t kPsi1Ba = 1919313510;
constexpr int32_t kOneDegBa = 11930465;
// Specific force at rest in body axes, f = R^T (0, 0, g) = g (sin th, sin ps cos th,
// cos ps cos th), here as Q14 factors of the local gravity (computed offline in double:
// 0.290285, 0.451105, -0.843952).
constexpr int32_t kHeldAccelQ14[3] = {4756, 7391, -13827};

int16_t HeldAccel(int axis) {
  return static_cast<int16_t>(fw::robot::kLocalGravityCounts * kHeldAccelQ14[axis] / 16384);
}

bool Near(BinaryAngle a, int32_t b_ba, int32_t tol_ba) {
  const int32_t d = (a - BinaryAngle::FromSigned(b_ba)).Signed();
  return d < tol_ba && d > -tol_ba;
}

// The scripted robot: IMU per the scenario; servos that report angle 0, speed 0, always fresh
// (a rig with the servos blocked), and record what they are sent.
class ScriptBoard : public BoardBase<ScriptBoard> {
 public:
  void SetTick(uint32_t tick) { tick_ = tick; }
  uint32_t NowUsImpl() { return tick_ * 1000u; }
  bool PollImuImpl(fw::ImuSample* out) {
    if (tick_ >= kImuStopAt) return false;
    *out = fw::ImuSample{};
    out->timestamp_us = tick_ * 1000u;
    if (tick_ < kReleaseAt) {
      for (int i = 0; i < 3; ++i) out->accel_raw[i] = HeldAccel(i);
    } else if (tick_ == kImpactAt) {
      out->accel_raw[2] = 32767;
    }
    if (tick_ >= kRollFrom && tick_ < kRollTo) out->gyro_raw[0] = kRollRateCounts;
    return true;
  }
  bool PollServoImpl(int /*index*/, fw::ServoFeedback* out) {
    *out = fw::ServoFeedback{};
    out->timestamp_us = tick_ * 1000u;
    return true;
  }
  void SendServoImpl(int index, const fw::ServoCommand& cmd) {
    sent_[index] = cmd;
    ++sends_;
  }
  const fw::ServoCommand& sent(int index) const { return sent_[index]; }
  uint32_t sends() const { return sends_; }

 private:
  uint32_t tick_ = 0;
  fw::ServoCommand sent_[fw::kNumServos];
  uint32_t sends_ = 0;
};

// Static instances: nothing of the self-test lives on the stack or a heap.
fw::Controller g_controller{fw::DefaultControllerConfig()};
ScriptBoard g_board;

class Checks {
 public:
  explicit Checks(SelfTestResult* r) : r_(r) {}
  void Expect(bool ok, const char* what) {
    ++r_->checks;
    if (!ok && r_->failures++ == 0) r_->first_failure = what;
  }

 private:
  SelfTestResult* r_;
};

// What the policy must decide for the scripted posture: the argmax of the table row of
// the state of (psi, theta) with the servos at 0 and no rates.
uint16_t ExpectedAction(const fw::QTable& table, int32_t psi_ba, int32_t theta_ba,
                        uint32_t* state) {
  fw::FeatureVector f;
  f.Set(fw::Feature::kPsi, psi_ba);
  f.Set(fw::Feature::kTheta, theta_ba);
  *state = fw::StateIndex(table.space, f);
  return fw::ArgmaxAction(table, *state);
}

// Speed-limited PD with the servo at 0 and Kp = 18/s: a target of 34 deg or more saturates
// (18/s * 0.593 rad = 10.7 rad/s > the 10.47 rad/s limit), so the command is exactly the
// signed limit; a smaller one only has to point the right way within the limit; 0 gives 0.
bool CommandMatches(const fw::ServoCommand& cmd, BinaryAngle target, int32_t limit_q16) {
  constexpr int32_t kSaturatingBa = 34 * kOneDegBa;
  const int32_t t = target.Signed();
  const int32_t v = cmd.velocity_rad_s.raw();
  bool ok = cmd.enabled && cmd.target == target;
  if (t >= kSaturatingBa || t <= -kSaturatingBa) {
    ok = ok && v == (t > 0 ? limit_q16 : -limit_q16);
  } else if (t != 0) {
    ok = ok && (t > 0 ? v > 0 && v <= limit_q16 : v < 0 && v >= -limit_q16);
  } else {
    ok = ok && v == 0;
  }
  return ok;
}

}  // namespace

SelfTestResult RunControllerSelfTest(const uint8_t* table, size_t size) {
  SelfTestResult r;
  Checks check(&r);
  const fw::ControllerConfig& cfg = g_controller.config();
  const int32_t limit_q16 = cfg.pd.limit_rad_s.raw();

  check.Expect(size > 8 && g_controller.Start(table, size - 8) != fw::QTableError::kOk,
               "truncated table refused");
  check.Expect(g_controller.phase() == fw::Phase::kFault, "refused table faults");
  check.Expect(g_controller.Start(table, size) == fw::QTableError::kOk, "table accepted");
  check.Expect(g_controller.phase() == fw::Phase::kHeld, "starts held");
  const fw::QTable& q = g_controller.table();

  Runner<ScriptBoard> runner(g_board, g_controller);
  uint32_t held_updates = 0;
  bool held_cadence_ok = true;
  int decisions = 0;
  bool decisions_ok = true;
  for (uint32_t tick = 0; tick < kEnd; ++tick) {
    g_board.SetTick(tick);
    const fw::TickOutputs& out = runner.Tick();
    const fw::Telemetry& t = out.telemetry;
    ++r.ticks;
    if (t.phase == fw::Phase::kHeld) {
      held_cadence_ok = held_cadence_ok && out.servo_update == (tick % cfg.servo_period_ticks == 0);
      held_updates += out.servo_update ? 1u : 0u;
    }
    if (tick + 1 == kReleaseAt) {
      check.Expect(t.phase == fw::Phase::kHeld, "no release while held");
      check.Expect(Near(t.psi, kPsi0Ba, kOneDegBa), "held psi within 1 deg");
      check.Expect(Near(t.theta, kTheta0Ba, kOneDegBa), "held theta within 1 deg");
    }
    if (t.phase == fw::Phase::kFalling && r.release_tick == 0) r.release_tick = tick;
    if (t.phase == fw::Phase::kFalling && (tick - r.release_tick) % cfg.policy_period_ticks == 0 &&
        decisions < 3) {
      uint32_t state = 0;
      const int32_t psi_ba = tick >= kRollTo ? kPsi1Ba : kPsi0Ba;
      const uint16_t action = ExpectedAction(q, psi_ba, kTheta0Ba, &state);
      r.actions[decisions++] = t.action;
      decisions_ok =
          decisions_ok && t.state_index == state && t.action == action && out.servo_update;
      for (int i = 0; i < fw::kNumServos; ++i) {
        decisions_ok = decisions_ok &&
                       CommandMatches(g_board.sent(i), fw::ActionTarget(q, action, i), limit_q16);
      }
    }
    if (tick == kRollTo + 50)
      check.Expect(Near(t.psi, kPsi1Ba, kOneDegBa), "rolled psi within 1 deg");
    if (t.phase == fw::Phase::kLanded && r.impact_tick == 0) r.impact_tick = tick;
    if (t.phase == fw::Phase::kFault && r.fault_tick == 0) {
      r.fault_tick = tick;
      check.Expect((t.flags & fw::flags::kImuStale) != 0u, "fault flags a stale IMU");
      bool safe = true;
      for (int i = 0; i < fw::kNumServos; ++i) {
        safe = safe && !g_board.sent(i).enabled && g_board.sent(i).velocity_rad_s.raw() == 0;
      }
      check.Expect(safe, "fault sends the safe output");
    }
  }
  check.Expect(held_cadence_ok, "held PD update every servo period, only then");
  check.Expect(
      held_updates == (r.release_tick + cfg.servo_period_ticks - 1) / cfg.servo_period_ticks,
      "held PD update count");
  check.Expect(r.release_tick == kReleaseAt + cfg.freefall_samples - 1u,
               "release after freefall_samples samples");
  check.Expect(decisions == 3 && decisions_ok, "policy picks the table's argmax, PD drives to it");
  check.Expect(r.impact_tick == kImpactAt, "impact at the saturated sample");
  // Last sample at kImuStopAt - 1; stale once the age exceeds imu_timeout_us.
  check.Expect(r.fault_tick == kImuStopAt - 1u + cfg.imu_timeout_us / 1000u + 1u,
               "IMU timeout faults on time");
  check.Expect(g_board.sends() > 0u, "commands reach the servos");
  return r;
}

}  // namespace felis::hal::cortexm
