// SPDX-License-Identifier: MIT
#include "felis/sim/closed_loop.hpp"

#include <stdexcept>

#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/runner.hpp"
#include "felis/hal/sim/sim_board.hpp"
#include "felis/sim/bus_loop.hpp"
#include "felis/sim/bus_model.hpp"

namespace felis::sim {

Flight FlyClosedLoop(const RobotParams& params, const DropSetup& setup, const Policy& policy,
                     const FlightObserver& observer, fw::ActionSelector* selector) {
  if (params.faults.Any()) return FlyOverBus(params, setup, policy, observer, selector);
  fw::Controller controller(fw::DefaultControllerConfig());
  controller.SetActionSelector(selector);
  const fw::QTableError err = controller.Start(policy.bytes.data(), policy.bytes.size());
  if (err != fw::QTableError::kOk) {
    throw std::runtime_error(std::string("controller refused the table: ") + QTableErrorName(err));
  }
  hal::sim::SimBoard board;
  hal::Runner<hal::sim::SimBoard> runner(board, controller);
  Plant plant(params, setup);
  Flight flight;
  const uint32_t period_us = 1000000u / static_cast<uint32_t>(params.imu.rate_hz);
  const uint32_t policy_ticks = controller.config().policy_period_ticks;
  // Servo feedback and commands cross the same MIT encode -> frame -> decode path as on the
  // CAN bus (docs/can.md, "Lockstep"), so `felis plant --can --lockstep` against
  // felis-fw lands bit for bit like this loop.
  const hal::canbus::CanBoardConfig bus;
  for (uint32_t tick = 0; !plant.done(); ++tick) {
    const uint32_t now_us = tick * period_us;
    board.SetTimeUs(now_us);
    fw::ImuSample imu;
    for (int i = 0; i < 3; ++i) {
      imu.gyro_raw[i] = ImuRawViaBus(plant.imu().gyro[i]);
      imu.accel_raw[i] = ImuRawViaBus(plant.imu().accel[i]);
    }
    imu.timestamp_us = now_us;
    board.PushImu(imu);
    for (int j = 0; j < fw::kNumServos; ++j) {
      const ServoFeedback fb = plant.servo_feedback(j);
      // The plant models no servo torque sensing: the reply carries 0 N m, as the CAN peer's.
      const fw::ServoFeedback via_bus =
          FeedbackViaBus(bus.motors[j], fb.angle_rad, fb.velocity_rad_s, 0.0, now_us);
      // Exact round trip: a binary angle and a Q16 are both exactly representable doubles.
      board.PushServoFeedback(j, hal::sim::SimBoard::RadFromAngle(via_bus.angle),
                              via_bus.velocity_rad_s.raw() / 65536.0, now_us);
    }
    const fw::TickOutputs& out = runner.Tick();
    for (int j = 0; j < fw::kNumServos; ++j) {
      fw::ServoCommand cmd;
      if (board.TakeCommand(j, &cmd))
        plant.SetServoCommand(j, CommandViaBus(bus.motors[j], cmd, bus.kd_velocity_unm_s_per_rad));
    }
    if (out.telemetry.phase == fw::Phase::kFalling &&
        (tick - controller.release_tick()) % policy_ticks == 0) {
      flight.released = true;
      flight.decisions.push_back({plant.time_s(), out.telemetry.state_index, out.telemetry.action});
    }
    plant.StepImuPeriod();
    if (observer) observer(plant, out);
  }
  flight.landing = plant.landing();
  flight.final_phase = controller.phase();
  return flight;
}

}  // namespace felis::sim
