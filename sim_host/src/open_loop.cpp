// SPDX-License-Identifier: MIT
#include "felis/sim/open_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace felis::sim {

ActionTargets TargetsForAction(const ControllerParams& controller, int action) {
  const int n = static_cast<int>(controller.action_levels_deg.size());
  if (action < 0 || action >= n * n) {
    throw std::invalid_argument("action " + std::to_string(action) + " out of range [0, " +
                                std::to_string(n * n - 1) + "]");
  }
  const double k = M_PI / 180.0;
  return {controller.action_levels_deg[action / n] * k,
          controller.action_levels_deg[action % n] * k};
}

int NeutralAction(const ControllerParams& controller) {
  const int n = static_cast<int>(controller.action_levels_deg.size());
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (std::fabs(controller.action_levels_deg[i]) <
        std::fabs(controller.action_levels_deg[best])) {
      best = i;
    }
  }
  return best * n + best;
}

LandingReport RunOpenLoopDrop(const RobotParams& params, const DropSetup& setup,
                              const std::vector<int>& actions, const PlantObserver& observer) {
  for (int a : actions) TargetsForAction(params.controller, a);  // validate before flying
  Plant plant(params, setup);
  const int imu_per_servo =
      static_cast<int>(std::lround(params.drop.servo_dt_s * params.imu.rate_hz));
  const int imu_per_policy =
      static_cast<int>(std::lround(params.drop.policy_dt_s * params.imu.rate_hz));
  const int hold_ticks = static_cast<int>(std::lround(params.drop.hold_s * params.imu.rate_hz));
  ActionTargets targets = TargetsForAction(params.controller, NeutralAction(params.controller));
  if (observer) observer(plant);
  for (long tick = 0; !plant.done(); ++tick) {
    const long fall_tick = tick - hold_ticks;
    if (fall_tick >= 0 && fall_tick % imu_per_policy == 0 && !actions.empty()) {
      const size_t k =
          std::min(static_cast<size_t>(fall_tick / imu_per_policy), actions.size() - 1);
      targets = TargetsForAction(params.controller, actions[k]);
    }
    if (tick % imu_per_servo == 0) {
      const double target[2] = {targets.servo1_rad, targets.servo2_rad};
      for (int j = 0; j < 2; ++j) {
        const ServoFeedback fb = plant.servo_feedback(j);
        plant.SetServoCommand(j, params.controller.kp_per_s * (target[j] - fb.angle_rad) -
                                     params.controller.kd * fb.velocity_rad_s);
      }
    }
    plant.StepImuPeriod();
    if (observer) observer(plant);
  }
  return plant.landing();
}

}  // namespace felis::sim
