// SPDX-License-Identifier: MIT
#include "felis/sim/bus_loop.hpp"

#include <deque>
#include <stdexcept>
#include <string>

#include "felis/can/decoder.hpp"
#include "felis/can/ids.hpp"
#include "felis/can/messages.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/canbus/frame_port.hpp"
#include "felis/hal/runner.hpp"
#include "felis/sim/bus_model.hpp"
#include "felis/sim/device_bus.hpp"
#include "felis/sim/memory_port.hpp"

namespace felis::sim {
namespace {

// Step k's device frames onto the bus (through the delay line with latency); returns how many
// reach the controller at this step.
uint8_t PutDeviceFrames(const StepFrames& frames, uint32_t k, DeviceDelayLine* line,
                        MemoryFramePort* bus, BusFlightReport* report) {
  for (const DeviceFrame& d : frames) {
    if (d.fate == FrameFate::kLost) ++report->frames_lost;
    if (d.fate == FrameFate::kSilenced) ++report->frames_silenced;
    if (d.fate != FrameFate::kSent) continue;
    ++report->frames_sent;
    line->Put(k, d.frame);
  }
  uint8_t n = 0;
  for (can::Frame f; line->TakeDue(k, &f); ++n) bus->to_controller.push_back(f);
  return n;
}

// The board's frames of one tick at the plant: MIT commands drive the servos; returns false
// if the tick did not end with DONE(k).
bool ApplyControllerFrames(uint32_t k, MemoryFramePort* bus, can::Decoder* dec, Plant* plant) {
  bool done = false;
  can::Message m;
  for (; !bus->to_plant.empty(); bus->to_plant.pop_front()) {
    if (dec->Decode(bus->to_plant.front(), &m) != can::Status::kOk) continue;
    if (m.kind == can::Kind::kMitCommand) {
      plant->SetServoCommand(static_cast<int>(m.motor_index), VelocityFromCommand(m.mit_command));
    } else if (m.kind == can::Kind::kLockstepDone) {
      done = m.done.step == k;
    }
  }
  return done;
}

}  // namespace

Flight FlyOverBus(const RobotParams& params, const DropSetup& setup, const Policy& policy,
                  const FlightObserver& observer, fw::ActionSelector* selector) {
  fw::Controller controller(fw::DefaultControllerConfig());
  controller.SetActionSelector(selector);
  const fw::QTableError err = controller.Start(policy.bytes.data(), policy.bytes.size());
  if (err != fw::QTableError::kOk) {
    throw std::runtime_error(std::string("controller refused the table: ") + QTableErrorName(err));
  }
  MemoryFramePort bus;
  hal::canbus::CanBoardConfig cfg;  // the defaults felis-fw and the images fly with
  cfg.lockstep = true;
  hal::canbus::CanBoard board;
  board.Open(&bus, cfg);
  hal::Runner<hal::canbus::CanBoard> runner(board, controller);
  can::Decoder dec(cfg.motors, fw::kNumServos);
  Plant plant(params, setup);
  Flight flight;
  flight.bus.over_bus = true;
  const uint32_t period_us = 1000000u / static_cast<uint32_t>(params.imu.rate_hz);
  DeviceDelayLine line(LatencyTicks(params.faults, period_us));
  const uint32_t policy_ticks = controller.config().policy_period_ticks;
  for (uint32_t k = 0; !plant.done(); ++k) {
    const StepFrames frames = DeviceFramesOfStep(plant, k, cfg.motors, params.faults, setup.seed);
    const uint8_t n = PutDeviceFrames(frames, k, &line, &bus, &flight.bus);
    bus.to_controller.push_back(can::Encode(can::LockstepSync{k, n}));
    if (board.BeginTick(can::kLockstepStepTimeoutMs) != hal::canbus::TickStart::kReady)
      throw std::runtime_error("bus loop: the board missed SYNC(" + std::to_string(k) + ")");
    const fw::TickOutputs& out = runner.Tick();
    board.EndTick();
    if (!ApplyControllerFrames(k, &bus, &dec, &plant))
      throw std::runtime_error("bus loop: no DONE(" + std::to_string(k) + ")");
    if (out.telemetry.phase == fw::Phase::kFault && flight.bus.controller_fault_s < 0)
      flight.bus.controller_fault_s = plant.time_s();
    if (out.telemetry.phase == fw::Phase::kFalling &&
        (k - controller.release_tick()) % policy_ticks == 0) {
      flight.released = true;
      flight.decisions.push_back({plant.time_s(), out.telemetry.state_index, out.telemetry.action});
    }
    flight.bus.controller_flags = out.telemetry.flags;
    plant.StepImuPeriod();
    if (observer) observer(plant, out);
  }
  const hal::canbus::CanBoardStats& st = board.stats();
  if (st.faulted) {
    flight.bus.board_fault_s = st.first_fault_us * 1e-6;
    flight.bus.board_fault_flags = st.first_fault_flags;
  }
  flight.bus.safe_commands = st.safe_commands;
  flight.landing = plant.landing();
  flight.final_phase = controller.phase();
  return flight;
}

}  // namespace felis::sim
