// SPDX-License-Identifier: MIT
// `felis plant --can IFACE --lockstep`: the Bullet plant as the robot's two MIT servos and its
// IMU on a CAN bus, driving the lockstep handshake of hal/socketcan/README.md: per 1 ms step k
// it sends IMU gyro + accel (seq k), both servos' MIT replies and SYNC(k), applies the MIT
// commands that arrive before DONE(k), then steps the physics. Replies are built with
// ReplyFromPlant() and commands read with VelocityFromCommand(), the same path the in-process
// loop (sim_host/src/closed_loop.cpp) runs through FeedbackViaBus()/CommandViaBus(), so the
// landing equals `felis drop --policy P --json` bit for bit.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "landing_json.hpp"
#include "felis/can/decoder.hpp"
#include "felis/can/ids.hpp"
#include "felis/hal/socketcan/board.hpp"
#include "felis/hal/socketcan/bus_model.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/hal/socketcan/candump_log.hpp"
#include "felis/sim/plant.hpp"
#include "felis/sim/robot_params.hpp"

namespace felis::tools {
namespace {

namespace sc = hal::socketcan;

struct PlantOptions {
  std::string iface, log_path;
  double psi0_deg = 180.0, theta0_deg = 0.0;
  uint64_t seed = 1;
  bool lockstep = false, json = true;
  int hello_timeout_s = 20;
};

// The bus with every frame logged (candump -L) when a log is open.
class LoggedBus {
 public:
  LoggedBus(sc::CanSocket* socket, sc::CandumpLogger* log) : socket_(socket), log_(log) {}
  void Send(const can::Frame& f) {
    if (socket_->Send(f) != sc::SendResult::kOk) throw std::runtime_error("CAN send failed");
    if (log_->is_open()) log_->Log(sc::MonotonicNs(), f);
  }
  bool Receive(can::Frame* f, int timeout_ms) {
    int64_t ts_ns = 0;
    if (socket_->Receive(f, &ts_ns, timeout_ms) != sc::RecvResult::kFrame) return false;
    if (log_->is_open()) log_->Log(ts_ns, *f);
    return true;
  }

 private:
  sc::CanSocket* socket_;
  sc::CandumpLogger* log_;
};

// Waits for the controller's CONTROL hello (it repeats it every 100 ms).
bool WaitHello(LoggedBus& bus, can::Decoder& dec, int timeout_s) {
  const int64_t end_ns = sc::MonotonicNs() + static_cast<int64_t>(timeout_s) * 1000000000;
  can::Frame f;
  can::Message m;
  while (sc::MonotonicNs() < end_ns) {
    if (bus.Receive(&f, 100) && dec.Decode(f, &m) == can::Status::kOk &&
        m.kind == can::Kind::kLockstepControl && m.control.op == can::LockstepOp::kHello) {
      return true;
    }
  }
  return false;
}

sim::LandingReport RunLockstep(const sim::RobotParams& params, const PlantOptions& o) {
  const sc::BoardConfig bus_cfg;  // servo ranges and ids the controller also uses
  sc::CanSocket socket;
  if (!socket.Open(o.iface, {{bus_cfg.motors[0].node_id},
                             {bus_cfg.motors[1].node_id},
                             {can::kTelemetryStatusId, 0x7FC},  // 0x100..0x103: DONE counts them
                             {can::kLockstepDoneId},
                             {can::kLockstepControlId}})) {
    throw std::runtime_error("plant: " + socket.error());
  }
  sc::CandumpLogger log;
  if (!o.log_path.empty() && !log.Open(o.log_path, o.iface))
    throw std::runtime_error(o.log_path + ": cannot write the candump log");
  LoggedBus bus(&socket, &log);
  can::Decoder dec(bus_cfg.motors, fw::kNumServos);
  if (!WaitHello(bus, dec, o.hello_timeout_s))
    throw std::runtime_error("plant: no CONTROL hello from a controller on " + o.iface);
  sim::Plant plant(params, sim::DropSetup{o.psi0_deg, o.theta0_deg, o.seed});
  can::Frame f;
  can::Message m;
  for (uint32_t k = 0; !plant.done(); ++k) {
    const uint16_t seq = static_cast<uint16_t>(k);
    const sim::ImuRaw& imu = plant.imu();
    can::ImuVector gyro{seq, {}}, accel{seq, {}};
    for (int i = 0; i < 3; ++i) {
      gyro.raw[i] = sc::ImuRawViaBus(imu.gyro[i]);
      accel.raw[i] = sc::ImuRawViaBus(imu.accel[i]);
    }
    bus.Send(can::EncodeImuGyro(gyro));
    bus.Send(can::EncodeImuAccel(accel));
    for (int j = 0; j < fw::kNumServos; ++j) {
      const sim::ServoFeedback fb = plant.servo_feedback(j);
      bus.Send(can::EncodeMitReply(
          bus_cfg.motors[j],
          sc::ReplyFromPlant(bus_cfg.motors[j], fb.angle_rad, fb.velocity_rad_s, 0.0), nullptr));
    }
    bus.Send(can::Encode(can::LockstepSync{k, 2 + fw::kNumServos}));
    uint32_t frames = 0;
    for (;;) {
      if (!bus.Receive(&f, 1000)) {
        bus.Send(can::Encode(can::LockstepControl{can::LockstepOp::kAbort}));
        throw std::runtime_error("plant: no DONE(" + std::to_string(k) + ") within 1 s");
      }
      if (dec.Decode(f, &m) != can::Status::kOk) {
        ++frames;  // a frame of the step all the same; the decoder counted the error
        continue;
      }
      if (m.kind == can::Kind::kLockstepControl) continue;  // a late hello
      if (m.kind == can::Kind::kLockstepDone) break;
      ++frames;
      if (m.kind == can::Kind::kMitCommand) {
        plant.SetServoCommand(static_cast<int>(m.motor_index), sc::VelocityFromCommand(m.mit_command));
      }
    }
    if (m.done.step != k || m.done.data_frames != frames) {
      bus.Send(can::Encode(can::LockstepControl{can::LockstepOp::kAbort}));
      throw std::runtime_error("plant: DONE(" + std::to_string(m.done.step) + ", " +
                               std::to_string(m.done.data_frames) + ") at step " +
                               std::to_string(k) + " after " + std::to_string(frames) + " frames");
    }
    plant.StepImuPeriod();
  }
  bus.Send(can::Encode(can::LockstepControl{can::LockstepOp::kEnd}));
  if (dec.counters().Errors() != 0) throw std::runtime_error("plant: undecodable frames");
  log.Close();
  return plant.landing();
}

}  // namespace

Runner AddPlantCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<PlantOptions>();
  app.add_option("--can", o->iface, "CAN interface (e.g. vcan0)")->required();
  app.add_option("--psi0", o->psi0_deg, "initial roll about the long axis, deg")
      ->capture_default_str()
      ->check(CLI::Range(-180.0, 180.0));
  app.add_option("--theta0", o->theta0_deg, "initial pitch of the long axis, deg")
      ->capture_default_str()
      ->check(CLI::Range(-90.0, 90.0));
  app.add_option("--seed", o->seed, "seed of the IMU bias and noise")->capture_default_str();
  app.add_flag("--lockstep", o->lockstep,
               "advance one 1 ms step only when the controller answered (DONE)");
  app.add_option("--log", o->log_path, "candump -L log of every frame");
  app.add_option("--hello-timeout", o->hello_timeout_s, "s to wait for the controller")
      ->capture_default_str();
  return [&common, o]() {
    if (!o->lockstep) throw std::runtime_error("plant: only --lockstep is implemented so far");
    const sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    const sim::LandingReport r = RunLockstep(params, *o);
    nlohmann::json j = LandingJson(r);  // the same object `felis drop --json` prints
    j["psi0_deg"] = o->psi0_deg;
    j["theta0_deg"] = o->theta0_deg;
    j["seed"] = o->seed;
    std::printf("%s\n", j.dump().c_str());
    return r.landed ? 0 : 2;
  };
}

}  // namespace felis::tools
