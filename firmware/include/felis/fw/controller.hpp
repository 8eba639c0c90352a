// SPDX-License-Identifier: MIT
// The controller: one Step() per 1 kHz IMU tick, a pure function of its state and the
// tick's inputs (no clock reads, no I/O), so golden vectors and the target replay it bit
// for bit; hal/include/felis/hal/runner.hpp drives it from a board.
//
// Phases: held -> falling (release: |a| below freefall for freefall_samples samples in a
// row) -> landed (impact: |a| spike after a blanking time, or max fall time). Fault (latched)
// on stale IMU or servo data or a refused table: servos get the safe output (velocity 0,
// disabled). The PD law runs every servo_period_ticks (held: holding the neutral pose;
// falling: tracking the policy's targets; landed: holding the last targets). The policy
// runs at release and then every policy_period_ticks while falling: posture -> state index
// -> argmax over the table row -> new targets. The telemetry posture (two atan2) is
// computed every posture_every_ticks only.
#ifndef FELIS_FW_CONTROLLER_HPP_
#define FELIS_FW_CONTROLLER_HPP_

#include <cstddef>
#include <cstdint>

#include "felis/fw/estimator.hpp"
#include "felis/fw/io.hpp"
#include "felis/fw/pd.hpp"
#include "felis/fw/posture.hpp"
#include "felis/fw/qtable.hpp"
#include "felis/fw/state.hpp"

namespace felis::fw {

struct ControllerConfig {
  EstimatorConfig estimator;
  PdGains pd;
  uint32_t imu_period_us = 1000;
  uint16_t servo_period_ticks = 20;
  uint16_t policy_period_ticks = 100;
  // Telemetry psi/theta are recomputed every this many ticks (tick % n == 0) and hold their
  // last value in between (0: never; 1: every tick). Two CORDIC atan2 cost about as much as
  // the rest of a tick; the CAN board publishes at 100 Hz (every 10th tick, socketcan
  // BoardConfig::telemetry_every_ticks), so 10 sends the same values as every tick would.
  // The policy quantizes its own posture (StateIndexFromQuat), whatever this is.
  uint16_t posture_every_ticks = 10;
  uint32_t imu_timeout_us = 0;      // no IMU sample for longer: fault
  uint32_t servo_timeout_us = 0;    // no feedback from a servo for longer: fault
  uint32_t max_fall_us = 0;         // falling this long: landed (never lands otherwise)
  uint32_t freefall_max_sq = 0;     // |a|^2 (counts^2) below: a free-fall sample
  uint16_t freefall_samples = 0;    // consecutive free-fall samples that make a release
  uint32_t impact_min_sq = 0;       // |a|^2 above, while falling: impact
  uint16_t impact_blank_ticks = 0;  // impact detection off this long after release
  BinaryAngle neutral[kNumServos];  // servo targets while held
};

// The defaults from config/robot.json (robot_constants.hpp) and the detector thresholds
// chosen from the plant's traces (controller.cpp says why).
ControllerConfig DefaultControllerConfig();

// Chooses the action at a policy tick instead of the table's argmax: the seam host-side
// training uses for exploration (Sarsa's epsilon-greedy), so the learner sees exactly the
// state the flying firmware computes. A slow path (10 Hz), hence a small virtual interface.
// The target never installs one.
class ActionSelector {
 public:
  // state_index: the quantized state of this policy tick; greedy: the table's argmax.
  virtual uint16_t SelectAction(uint32_t state_index, uint16_t greedy) = 0;

 protected:
  ~ActionSelector() = default;
};

class Controller {
 public:
  explicit Controller(const ControllerConfig& config);

  // Validate the policy table (caller-owned, must outlive the controller) and reset to
  // held. A refused table puts the controller in fault (kBadTable) and returns the error.
  QTableError Start(const uint8_t* table, size_t size);
  // nullptr (the default) flies the table's argmax. Survives Start().
  void SetActionSelector(ActionSelector* selector) { selector_ = selector; }

  TickOutputs Step(const TickInputs& in);

  Phase phase() const { return phase_; }
  const Estimator& estimator() const { return est_; }
  const QTable& table() const { return table_; }
  const ControllerConfig& config() const { return cfg_; }
  uint32_t release_tick() const { return release_tick_; }  // valid once falling
  uint32_t impact_tick() const { return impact_tick_; }    // valid once landed

  // The features the state dimensions can read (exposed for tests and tools).
  FeatureVector Features(const Posture& p) const;

 private:
  // The jobs of one Step(), in order.
  void StartClocksOnce(uint32_t now_us);
  void ProcessImu(const ImuSample& imu);
  void UpdatePhase(const AccelInfo& a);
  void CheckStaleness(const TickInputs& in);
  void Decide();        // the policy decision: posture -> state index -> action -> servo targets
  bool UpdateServos();  // the PD law when its period comes; true if the commands changed
  void SafeOutputs(ServoCommand cmd[kNumServos]) const;
  TickOutputs Outputs(uint32_t now_us, bool servo_update, const ServoCommand* cmd) const;

  ControllerConfig cfg_;
  Estimator est_;
  QTable table_;
  Phase phase_ = Phase::kFault;
  uint16_t flags_ = flags::kBadTable;
  uint32_t tick_ = 0;        // ticks since Start
  uint32_t phase_tick_ = 0;  // ticks since entering the current phase
  uint32_t release_tick_ = 0;
  uint32_t impact_tick_ = 0;
  uint16_t freefall_run_ = 0;
  bool have_time_ = false;
  bool have_imu_ = false;
  uint32_t last_imu_us_ = 0;
  uint32_t last_servo_us_[kNumServos] = {0, 0};
  ServoFeedback fb_[kNumServos];
  BinaryAngle target_[kNumServos];
  ServoCommand cmd_[kNumServos];
  uint16_t action_ = 0;
  uint32_t state_index_ = 0;
  Posture posture_;  // the last computed posture (telemetry)
  ActionSelector* selector_ = nullptr;
};

}  // namespace felis::fw

#endif  // FELIS_FW_CONTROLLER_HPP_
