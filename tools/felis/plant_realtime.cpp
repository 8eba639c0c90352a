// SPDX-License-Identifier: MIT
// `felis plant --can IFACE` in real time: the wall clock (CLOCK_MONOTONIC) paces the plant.
// Step k is due at t0 + k * 1 ms * time_scale: the plant sends IMU sample k (gyro + accel, seq
// k) and, every 1000 / --reply-rate-hz steps, both servos' MIT replies (default every step,
// as the in-process loop feeds the firmware), then advances the physics one 1 ms IMU period.
// Between steps it receives: every MIT command is applied at once (it takes effect from the
// next physics step, <= 1 ms later, as the plant steps in 1 ms periods); with
// --reply-rate-hz 0 each command is answered at once with that servo's reply, as a bare MIT
// servo does. The servo model zeroes a command older than servo.command_timeout_s (plant
// time). A late step (the physics fell behind the wall clock) runs at once and is counted;
// the plant then catches up. The fault schedule (felis/sim/faults.hpp, sim::FateOf, the draw the
// in-process loop makes) applies to the IMU and reply frames; its latency is a wall-time queue
// in PlantBus.
// After the drop (or --max-time-s) the plant sends CONTROL end, which stops felis-fw.
// Before the clock starts, a throwaway drop is flown open loop (unless --no-warm-up): a host
// that translates code on first use (QEMU TCG) would otherwise stall for tens of ms the first
// time each Bullet path runs, mid-flight; natively it costs ~0.1 s.
#include <algorithm>
#include <stdexcept>

#include "felis/can/decoder.hpp"
#include "felis/can/ids.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/sim/bus_model.hpp"
#include "plant_run.hpp"

namespace felis::tools {
namespace {

namespace sc = hal::socketcan;

class RealTimePlant {
 public:
  RealTimePlant(const sim::RobotParams& params, const PlantOptions& o, PlantBus* bus)
      : o_(o), bus_(bus), plant_(params, o.drop) {}

  PlantRun Run() {
    const int64_t step_ns = int64_t{1000000} * o_.time_scale;
    const int64_t t0 = sc::MonotonicNs();
    PlantRun run;
    int64_t late_steps = 0, late_held = 0, max_late_ns = 0;
    for (uint32_t k = 0; !plant_.done(); ++k) {
      if (o_.max_time_s > 0 && plant_.time_s() >= o_.max_time_s) {
        run.cut_short = true;
        break;
      }
      const int64_t due = t0 + int64_t{k} * step_ns;
      Service(due);
      const int64_t late = sc::MonotonicNs() - due;
      max_late_ns = std::max(max_late_ns, late);
      if (late > step_ns) {
        ++late_steps;
        if (plant_.stage() == sim::DropStage::kHeld) ++late_held;
      }
      SendImu(k);
      if (o_.reply_rate_hz > 0 && k % static_cast<uint32_t>(1000 / o_.reply_rate_hz) == 0) {
        for (int j = 0; j < fw::kNumServos; ++j) Reply(j);
      }
      plant_.StepImuPeriod();
    }
    const int64_t t_end = sc::MonotonicNs();
    while (!bus_->queue_empty()) Service(bus_->next_due_ns());  // delayed frames still go out
    bus_->SendControl(can::Encode(can::LockstepControl{can::LockstepOp::kEnd}));
    run.landing = plant_.landing();
    run.bus = bus_->Report();
    run.bus["mode"] = "real time";
    run.bus["time_scale"] = o_.time_scale;
    run.bus["reply_rate_hz"] = o_.reply_rate_hz;
    run.bus["plant_time_s"] = plant_.time_s();
    run.bus["wall_time_s"] = static_cast<double>(t_end - t0) / 1e9;
    run.bus["late_steps"] = late_steps;      // began more than one step period after their time
    run.bus["late_steps_held"] = late_held;  // of which in the held phase (no physics)
    run.bus["max_late_ms"] = static_cast<double>(max_late_ns) / 1e6;
    run.bus["decode_errors"] = dec_.counters().Errors();
    return run;
  }

 private:
  sim::FrameFate Fate(sim::FaultDevice d, const can::Frame& f, uint64_t index) const {
    return sim::FateOf(o_.faults, o_.fault_seed, d, f.id, index, plant_.time_s(),
                       plant_.release_time_s());
  }

  void SendImu(uint32_t k) {
    const uint16_t seq = static_cast<uint16_t>(k);
    const sim::ImuRaw& imu = plant_.imu();
    can::ImuVector gyro{seq, {}}, accel{seq, {}};
    for (int i = 0; i < 3; ++i) {
      gyro.raw[i] = sim::ImuRawViaBus(imu.gyro[i]);
      accel.raw[i] = sim::ImuRawViaBus(imu.accel[i]);
    }
    const can::Frame g = can::EncodeImuGyro(gyro), a = can::EncodeImuAccel(accel);
    bus_->SendDevice(g, Fate(sim::FaultDevice::kImu, g, k));
    if (bus_->SendDevice(a, Fate(sim::FaultDevice::kImu, a, k))) ++bus_->counters().imu_samples;
  }

  void Reply(int j) {
    const sim::ServoFeedback fb = plant_.servo_feedback(j);
    const can::MotorConfig& motor = cfg_.motors[j];
    const can::Frame f = can::EncodeMitReply(
        motor, sim::ReplyFromPlant(motor, fb.angle_rad, fb.velocity_rad_s, 0.0), nullptr);
    const uint64_t index = reply_count_[j]++ * fw::kNumServos + static_cast<uint64_t>(j);
    if (bus_->SendDevice(f, Fate(sim::ServoDevice(j), f, index))) ++bus_->counters().replies;
  }

  // Receives and answers until `until_ns` (CLOCK_MONOTONIC), sending delayed frames when due.
  void Service(int64_t until_ns) {
    can::Frame f;
    can::Message m;
    int64_t rx_ns = 0;
    for (;;) {
      const int64_t now = sc::MonotonicNs();
      bus_->Pump(now);
      // Late or not, whatever already arrived is read (a late step must not starve the
      // commands); only the wait is skipped.
      const int64_t wait_ns = std::max<int64_t>(0, std::min(until_ns, bus_->next_due_ns()) - now);
      if (!bus_->Receive(&f, &rx_ns, wait_ns)) {
        if (now >= until_ns) return;
        continue;
      }
      if (dec_.Decode(f, &m) != can::Status::kOk) continue;  // counted by the decoder
      switch (m.kind) {
        case can::Kind::kMitCommand:
          ++bus_->counters().commands;
          bus_->NoteCommand(rx_ns);
          plant_.SetServoCommand(static_cast<int>(m.motor_index),
                                 sim::VelocityFromCommand(m.mit_command));
          if (o_.reply_rate_hz == 0) Reply(static_cast<int>(m.motor_index));
          break;
        case can::Kind::kMitSpecial:  // enter / exit motor mode, set zero: a servo answers too
          if (o_.reply_rate_hz == 0) Reply(static_cast<int>(m.motor_index));
          break;
        case can::Kind::kTelemetryStatus:
        case can::Kind::kTelemetryAttitude:
        case can::Kind::kTelemetryServo:
        case can::Kind::kTelemetryBus:
          ++bus_->counters().telemetry;
          break;
        default:  // late hellos
          ++bus_->counters().other;
          break;
      }
    }
  }

  const PlantOptions& o_;
  PlantBus* bus_;
  const hal::canbus::CanBoardConfig cfg_;  // servo ranges and ids the controller also uses
  can::Decoder dec_{cfg_.motors, fw::kNumServos};
  sim::Plant plant_;
  uint64_t reply_count_[fw::kNumServos] = {0, 0};
};

}  // namespace

PlantRun RunRealTime(const sim::RobotParams& params, const PlantOptions& o, PlantLink& link) {
  // The latency is plant time, like every other time.
  PlantBus bus(link, o.log_path, o.faults.latency_ms * o.time_scale);
  if (o.warm_up) {
    sim::Plant warm(params, o.drop);
    for (int k = 0; !warm.done(); ++k) {
      warm.SetServoCommand(k % 2, (k / 20) % 2 == 0 ? 5.0 : -5.0);  // move the joints too
      warm.StepImuPeriod();
    }
  }
  WaitHello(bus, false, o.hello_timeout_s);
  RealTimePlant plant(params, o, &bus);
  return plant.Run();
}

}  // namespace felis::tools
