// SPDX-License-Identifier: MIT
#include "felis/fw/controller.hpp"

#include "felis/fw/robot_constants.hpp"

namespace felis::fw {
namespace {

uint32_t SqCounts(int64_t counts) {
  return static_cast<uint32_t>(counts * counts);
}

// Wrap-safe "a is later than b by more than limit" on a 32-bit microsecond clock.
bool OlderThan(uint32_t now, uint32_t then, uint32_t limit) {
  const uint32_t age = now - then;
  return age < 0x80000000u && age > limit;  // a timestamp from the "future" is not stale
}

}  // namespace

ControllerConfig DefaultControllerConfig() {
  ControllerConfig c;
  c.estimator = DefaultEstimatorConfig();
  c.pd.kp_rad_s_per_ba_q48 = robot::kKpRadSPerBaQ48;
  c.pd.kd_q32 = robot::kKdQ32;
  c.pd.limit_rad_s = Q16::FromRaw(robot::kServoSpeedLimitRadSQ16);
  c.imu_period_us = robot::kImuPeriodUs;
  c.servo_period_ticks = robot::kServoPeriodTicks;
  c.policy_period_ticks = robot::kPolicyPeriodTicks;
  c.imu_timeout_us = 10 * robot::kImuPeriodUs;  // 10 samples missed in a row
  c.servo_timeout_us = robot::kServoCommandTimeoutUs;
  c.max_fall_us = robot::kMaxFallUs;
  // Thresholds from the plant's traces (tests/data/fall_*.csv, IMU 5 mm above the front
  // body centre): held, |a| reads 1 local g +- bias (469..542 counts at g/4); in free fall
  // the accelerometer bias and noise remain (14..44 counts) until the servos move, then the
  // flailing and the servo reactions reach 2.5 g (5109 counts); ground contact gives
  // 22..28 g (saturating the +-16 g range on some axis).
  // Free fall: |a| < 0.3 local g for 3 samples in a row (3 ms at 1 kHz).
  c.freefall_max_sq = SqCounts(robot::kLocalGravityCounts * 3 / 10);
  c.freefall_samples = 3;
  // Impact: |a| > 6 g (standard g, whatever the local gravity: 2.4x the flailing peak) or
  // a saturated axis, after 20 ms of flight.
  c.impact_min_sq = SqCounts(6 * int64_t{robot::kAccelCountsPerG});
  c.impact_blank_ticks = 20;
  const int neutral_level = robot::kNumActionLevels / 2;
  for (BinaryAngle& n : c.neutral)
    n = BinaryAngle::FromSigned(robot::kActionLevelsBa[neutral_level]);
  return c;
}

Controller::Controller(const ControllerConfig& config) : cfg_(config), est_(config.estimator) {}

QTableError Controller::Start(const uint8_t* table, size_t size) {
  ActionSelector* const selector = selector_;
  *this = Controller(cfg_);
  selector_ = selector;
  const QTableError err = ParseQTable(table, size, &table_);
  if (err != QTableError::kOk) return err;  // stays in fault with kBadTable
  phase_ = Phase::kHeld;
  flags_ = 0;
  for (int i = 0; i < kNumServos; ++i) target_[i] = cfg_.neutral[i];
  return err;
}

FeatureVector Controller::Features(const Posture& p) const {
  FeatureVector f;
  f.Set(Feature::kPsi, p.psi.Signed());
  f.Set(Feature::kTheta, p.theta.Signed());
  f.Set(Feature::kJoint1, fb_[0].angle.Signed());
  f.Set(Feature::kJoint2, fb_[1].angle.Signed());
  const Q20* w = est_.rate_rad_s();
  f.Set(Feature::kRollRate, w[0].Convert<16>().raw());
  f.Set(Feature::kPitchRate, w[1].Convert<16>().raw());
  f.Set(Feature::kYawRate, w[2].Convert<16>().raw());
  f.Set(Feature::kJoint1Rate, fb_[0].velocity_rad_s.raw());
  f.Set(Feature::kJoint2Rate, fb_[1].velocity_rad_s.raw());
  // Every drop starts from the same height, so the decision index says how much fall is left.
  f.Set(Feature::kDecision, static_cast<int32_t>(phase_tick_ / cfg_.policy_period_ticks));
  return f;
}

void Controller::UpdatePhase(const AccelInfo& a) {
  if (phase_ == Phase::kHeld) {
    freefall_run_ = a.norm_sq < cfg_.freefall_max_sq
                        ? static_cast<uint16_t>(freefall_run_ < 0xFFFF ? freefall_run_ + 1 : 0xFFFF)
                        : 0;
    if (freefall_run_ >= cfg_.freefall_samples && est_.initialized()) {
      phase_ = Phase::kFalling;
      phase_tick_ = 0;
      release_tick_ = tick_;
    }
  } else if (phase_ == Phase::kFalling) {
    const bool impact =
        phase_tick_ >= cfg_.impact_blank_ticks && (a.norm_sq > cfg_.impact_min_sq || a.saturated);
    const bool timeout = uint64_t{phase_tick_} * cfg_.imu_period_us >= cfg_.max_fall_us;
    if (impact || timeout) {
      phase_ = Phase::kLanded;
      phase_tick_ = 0;
      impact_tick_ = tick_;
    }
  }
}

void Controller::Decide() {
  // = StateIndex(table_.space, Features(PostureFromQuat(attitude))), with the CORDIC stopped
  // early when the bins allow (posture.hpp).
  state_index_ = StateIndexFromQuat(table_.space, est_.attitude(), Features(Posture{}));
  action_ = ArgmaxAction(table_, state_index_);
  if (selector_ != nullptr) action_ = selector_->SelectAction(state_index_, action_);
  if (action_ >= table_.num_actions) action_ = 0;
  for (int i = 0; i < kNumServos; ++i) target_[i] = ActionTarget(table_, action_, i);
}

void Controller::SafeOutputs(ServoCommand cmd[kNumServos]) const {
  for (int i = 0; i < kNumServos; ++i) {
    cmd[i].velocity_rad_s = Q16::FromRaw(0);
    cmd[i].target = target_[i];
    cmd[i].enabled = false;
  }
}

// Step()'s jobs. `inline`: each has one call site, in Step(); out of line they cost about 20
// instructions per tick on the Cortex-M4 (tests/bench/target/target_bench.py).
inline void Controller::StartClocksOnce(uint32_t now_us) {
  if (have_time_) return;
  have_time_ = true;  // the staleness clocks start at the first tick (grace period)
  last_imu_us_ = now_us;
  for (uint32_t& t : last_servo_us_) t = now_us;
}

inline void Controller::ProcessImu(const ImuSample& imu) {
  uint32_t periods = 1;
  if (have_imu_) {
    const uint32_t dt_us = imu.timestamp_us - last_imu_us_;
    periods = (dt_us + cfg_.imu_period_us / 2) / cfg_.imu_period_us;
  }
  have_imu_ = true;
  last_imu_us_ = imu.timestamp_us;
  const AccelInfo a = Summarize(imu);
  est_.Update(imu, a, periods, phase_ == Phase::kHeld || phase_ == Phase::kLanded);
  if (est_.gyro_saturated()) flags_ |= flags::kGyroSaturated;
  if (a.saturated) flags_ |= flags::kAccelSaturated;
  if (!est_.accel_used()) flags_ |= flags::kAccelGated;
  UpdatePhase(a);
}

inline void Controller::CheckStaleness(const TickInputs& in) {
  for (int i = 0; i < kNumServos; ++i) {
    if (in.servo_fresh[i]) {
      fb_[i] = in.servo[i];
      last_servo_us_[i] = in.servo[i].timestamp_us;
    }
    if (phase_ != Phase::kFault && OlderThan(in.now_us, last_servo_us_[i], cfg_.servo_timeout_us)) {
      flags_ |= flags::kServoStale;
    }
  }
  if (phase_ != Phase::kFault && OlderThan(in.now_us, last_imu_us_, cfg_.imu_timeout_us)) {
    flags_ |= flags::kImuStale;
  }
  if ((flags_ & flags::kFaultMask) != 0) phase_ = Phase::kFault;
}

inline bool Controller::UpdateServos() {
  const uint32_t servo_clock = phase_ == Phase::kHeld ? tick_ : phase_tick_;
  if (servo_clock % cfg_.servo_period_ticks != 0) return false;
  for (int i = 0; i < kNumServos; ++i) {
    cmd_[i].target = target_[i];
    cmd_[i].velocity_rad_s = PdCommand(cfg_.pd, target_[i], fb_[i].angle, fb_[i].velocity_rad_s);
    cmd_[i].enabled = true;
  }
  return true;
}

inline TickOutputs Controller::Outputs(uint32_t now_us, bool servo_update, const ServoCommand* cmd) const {
  // Every member given: no zero-fill of the whole struct (a memset call) before the stores.
  const Quat& q = est_.attitude();
  static_assert(kNumServos == 2, "the initializer below lists two commands");
  return {servo_update,
          {cmd[0], cmd[1]},
          {tick_,
           now_us,
           phase_,
           static_cast<uint8_t>(action_),
           flags_,
           state_index_,
           posture_.psi,
           posture_.theta,
           {q.w, q.x, q.y, q.z}}};
}

TickOutputs Controller::Step(const TickInputs& in) {
  StartClocksOnce(in.now_us);
  flags_ &= flags::kFaultMask;  // warnings are per tick, faults latch
  if (in.imu_fresh && phase_ != Phase::kFault) ProcessImu(in.imu);
  if (est_.bias_calibrated()) flags_ |= flags::kBiasCalibrated;
  CheckStaleness(in);
  if (cfg_.posture_every_ticks != 0 && tick_ % cfg_.posture_every_ticks == 0) {
    posture_ = PostureFromQuat(est_.attitude());  // telemetry only
  }
  ServoCommand safe[kNumServos];
  const ServoCommand* cmd = cmd_;
  bool servo_update = true;
  if (phase_ == Phase::kFault) {
    SafeOutputs(safe);
    cmd = safe;
  } else {
    if (phase_ == Phase::kFalling && phase_tick_ % cfg_.policy_period_ticks == 0) Decide();
    servo_update = UpdateServos();
  }
  const TickOutputs out = Outputs(in.now_us, servo_update, cmd);
  ++tick_;
  if (phase_ != Phase::kFault && phase_tick_ < 0xFFFFFFFFu) ++phase_tick_;
  return out;
}

}  // namespace felis::fw
