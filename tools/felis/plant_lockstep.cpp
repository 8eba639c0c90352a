// SPDX-License-Identifier: MIT
// The lockstep plant (`felis plant --can IFACE --lockstep`, `felis pil`): per 1 ms step k the plant
// sends IMU gyro + accel (seq k), both servos' MIT replies and SYNC(k, frames actually sent),
// applies the MIT commands that arrive before DONE(k), then steps the physics
// (docs/can.md). Replies are built with sim::ReplyFromPlant() and commands read with
// sim::VelocityFromCommand(), the same path the in-process loop (sim_host/src/closed_loop.cpp) runs
// through sim::FeedbackViaBus()/sim::CommandViaBus(), so without fault injection the landing equals
// `felis drop --policy P --json` bit for bit. The step's device frames and their fates under the
// fault schedule come from sim::DeviceFramesOfStep, latency from sim::DeviceDelayLine: the code
// the in-process bus loop (felis drop/eval --fault, sim_host/src/bus_loop.cpp) runs, so with the
// same schedule and seed the controller gets the same frames either way. SYNC counts only what
// was sent in its step.
#include <stdexcept>
#include <string>

#include "felis/can/decoder.hpp"
#include "felis/can/ids.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/sim/bus_model.hpp"
#include "felis/sim/device_bus.hpp"
#include "plant_run.hpp"

namespace felis::tools {

namespace sc = hal::socketcan;

void WaitHello(PlantBus& bus, bool lockstep, int timeout_s) {
  const hal::canbus::CanBoardConfig cfg;
  can::Decoder dec(cfg.motors, fw::kNumServos);
  const int64_t end_ns = sc::MonotonicNs() + static_cast<int64_t>(timeout_s) * 1000000000;
  const can::LockstepMode want =
      lockstep ? can::LockstepMode::kLockstep : can::LockstepMode::kRealTime;
  can::Frame f;
  can::Message m;
  int64_t ts = 0;
  while (sc::MonotonicNs() < end_ns) {
    if (bus.Receive(&f, &ts, 100000000) && dec.Decode(f, &m) == can::Status::kOk &&
        m.kind == can::Kind::kLockstepControl && m.control.op == can::LockstepOp::kHello) {
      if (m.control.mode != want)
        throw std::runtime_error(std::string("plant: the controller runs in ") +
                                 (lockstep ? "real time" : "lockstep") + " mode, the plant in " +
                                 (lockstep ? "lockstep" : "real time"));
      return;
    }
  }
  throw std::runtime_error("plant: no CONTROL hello from a controller within " +
                           std::to_string(timeout_s) + " s");
}

namespace {

// Step k's device frames: the lost and silenced counted, the sent through the delay line;
// returns how many went out at this step (what SYNC(k) announces).
uint32_t SendStepFrames(const sim::Plant& plant, uint32_t k, const PlantOptions& o,
                        const can::MotorConfig* motors, sim::DeviceDelayLine* line, PlantBus* bus) {
  for (const sim::DeviceFrame& d :
       sim::DeviceFramesOfStep(plant, k, motors, o.faults, o.fault_seed)) {
    if (d.fate == sim::FrameFate::kSent) {
      line->Put(k, d.frame);
    } else {
      bus->SendDevice(d.frame, d.fate);  // counted
    }
  }
  uint32_t sent = 0;
  for (can::Frame due; line->TakeDue(k, &due);) {
    if (!bus->SendDevice(due, sim::FrameFate::kSent)) continue;
    ++sent;
    if (due.id == can::kImuAccelId) ++bus->counters().imu_samples;
    if (due.id != can::kImuAccelId && due.id != can::kImuGyroId) ++bus->counters().replies;
  }
  return sent;
}

}  // namespace

PlantRun RunLockstep(const sim::RobotParams& params, const PlantOptions& o, PlantLink& link) {
  const hal::canbus::CanBoardConfig bus_cfg;  // servo ranges and ids the controller also uses
  PlantBus bus(link, o.log_path, 0.0);
  can::Decoder dec(bus_cfg.motors, fw::kNumServos);
  WaitHello(bus, true, o.hello_timeout_s);
  sim::Plant plant(params, o.drop);
  sim::DeviceDelayLine line(sim::LatencyTicks(o.faults, 1000000u / params.imu.rate_hz));
  can::Frame f;
  can::Message m;
  int64_t ts = 0;
  PlantRun run;
  for (uint32_t k = 0; !plant.done(); ++k) {
    if (o.max_time_s > 0 && plant.time_s() >= o.max_time_s) {
      run.cut_short = true;
      break;
    }
    if (o.on_step) o.on_step(k);
    const uint32_t sent = SendStepFrames(plant, k, o, bus_cfg.motors, &line, &bus);
    if (!bus.SendControl(can::Encode(can::LockstepSync{k, static_cast<uint8_t>(sent)})))
      throw std::runtime_error("plant: CAN send failed");
    uint32_t frames = 0;
    for (;;) {
      if (!bus.Receive(&f, &ts, int64_t{can::kLockstepStepTimeoutMs} * 1000000)) {
        bus.SendControl(can::Encode(can::LockstepControl{can::LockstepOp::kAbort}));
        throw std::runtime_error("plant: no DONE(" + std::to_string(k) + ") within " +
                                 std::to_string(can::kLockstepStepTimeoutMs) + " ms");
      }
      if (dec.Decode(f, &m) != can::Status::kOk) {
        ++frames;  // a frame of the step all the same; the decoder counted the error
        continue;
      }
      if (m.kind == can::Kind::kLockstepControl) continue;  // a late hello
      if (m.kind == can::Kind::kLockstepDone) break;
      ++frames;
      if (m.kind == can::Kind::kMitCommand) {
        ++bus.counters().commands;
        plant.SetServoCommand(static_cast<int>(m.motor_index),
                              sim::VelocityFromCommand(m.mit_command));
      } else {
        ++bus.counters().telemetry;
      }
    }
    if (m.done.step != k || m.done.data_frames != frames) {
      bus.SendControl(can::Encode(can::LockstepControl{can::LockstepOp::kAbort}));
      throw std::runtime_error("plant: DONE(" + std::to_string(m.done.step) + ", " +
                               std::to_string(m.done.data_frames) + ") at step " +
                               std::to_string(k) + " after " + std::to_string(frames) + " frames");
    }
    plant.StepImuPeriod();
  }
  bus.SendControl(can::Encode(can::LockstepControl{can::LockstepOp::kEnd}));
  if (dec.counters().Errors() != 0) throw std::runtime_error("plant: undecodable frames");
  run.landing = plant.landing();
  run.bus = bus.Report();
  run.bus["mode"] = "lockstep";
  run.bus["plant_time_s"] = plant.time_s();
  return run;
}

}  // namespace felis::tools
