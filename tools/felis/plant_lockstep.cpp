// SPDX-License-Identifier: MIT
// The lockstep plant (`felis plant --can IFACE --lockstep`, `felis pil`): per 1 ms step k the plant
// sends IMU gyro + accel (seq k), both servos' MIT replies and SYNC(k, frames actually sent),
// applies the MIT commands that arrive before DONE(k), then steps the physics
// (docs/can.md). Replies are built with sim::ReplyFromPlant() and commands read with
// sim::VelocityFromCommand(), the same path the in-process loop (sim_host/src/closed_loop.cpp) runs
// through sim::FeedbackViaBus()/sim::CommandViaBus(), so without fault injection the landing equals
// `felis drop --policy P --json` bit for bit. With --drop-fraction or silencing the run stays
// deterministic (the drops are a function of the seed and the frame, SYNC counts only what was
// sent).
#include <stdexcept>
#include <string>

#include "felis/can/decoder.hpp"
#include "felis/can/ids.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/sim/bus_model.hpp"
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

PlantRun RunLockstep(const sim::RobotParams& params, const PlantOptions& o, PlantLink& link) {
  const hal::canbus::CanBoardConfig bus_cfg;  // servo ranges and ids the controller also uses
  PlantBus bus(link, o.log_path, o.faults);
  can::Decoder dec(bus_cfg.motors, fw::kNumServos);
  WaitHello(bus, true, o.hello_timeout_s);
  sim::Plant plant(params, o.drop);
  const double silence_at = o.faults.silence_at_s;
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
    const bool silent = silence_at >= 0 && plant.time_s() >= silence_at;
    const uint16_t seq = static_cast<uint16_t>(k);
    const sim::ImuRaw& imu = plant.imu();
    can::ImuVector gyro{seq, {}}, accel{seq, {}};
    for (int i = 0; i < 3; ++i) {
      gyro.raw[i] = sim::ImuRawViaBus(imu.gyro[i]);
      accel.raw[i] = sim::ImuRawViaBus(imu.accel[i]);
    }
    const bool imu_silent = silent && o.faults.silence_imu;
    uint32_t sent = 0;
    sent += bus.SendDevice(can::EncodeImuGyro(gyro), k, imu_silent) ? 1 : 0;
    const bool accel_sent = bus.SendDevice(can::EncodeImuAccel(accel), k, imu_silent);
    sent += accel_sent ? 1 : 0;
    bus.counters().imu_samples += accel_sent ? 1 : 0;
    for (int j = 0; j < fw::kNumServos; ++j) {
      const sim::ServoFeedback fb = plant.servo_feedback(j);
      const bool ok = bus.SendDevice(
          can::EncodeMitReply(
              bus_cfg.motors[j],
              sim::ReplyFromPlant(bus_cfg.motors[j], fb.angle_rad, fb.velocity_rad_s, 0.0),
              nullptr),
          uint64_t{k} * fw::kNumServos + static_cast<uint64_t>(j),  // both replies share ID 0
          silent && o.faults.silence_servo == j + 1);
      sent += ok ? 1 : 0;
      bus.counters().replies += ok ? 1 : 0;
    }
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
