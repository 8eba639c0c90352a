// SPDX-License-Identifier: MIT
// `felis plant --can IFACE [--lockstep]`: the Bullet plant as the robot's two MIT servos and
// its IMU on a CAN bus, in lockstep (plant_lockstep.cpp) or in real time (plant_realtime.cpp),
// with fault injection on the plant's outgoing device frames (plant_bus.hpp). Prints two JSON
// lines: the landing (the object `felis drop --json` prints) and the bus report.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "landing_json.hpp"
#include "plant_run.hpp"

namespace felis::tools {
namespace {

void CheckFaultOptions(const PlantOptions& o, bool silence_at_given) {
  const FaultOptions& f = o.faults;
  const bool silencing = f.silence_imu || f.silence_servo != 0;
  if (silencing && !silence_at_given)
    throw CLI::ValidationError("--silence-servo/--silence-imu need --silence-at-s T");
  if (silence_at_given && !silencing)
    throw CLI::ValidationError("--silence-at-s needs --silence-servo N or --silence-imu");
  if (o.lockstep && f.latency_ms > 0)
    throw CLI::ValidationError(
        "--latency-ms has no effect in --lockstep (the controller waits for each SYNC): "
        "use it in real time");
  if (o.lockstep && o.time_scale != 1)
    throw CLI::ValidationError("--time-scale applies to real time only");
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
  app.add_option("--seed", o->seed, "seed of the IMU bias and noise and of --drop-fraction")
      ->capture_default_str();
  app.add_flag("--lockstep", o->lockstep,
               "advance one 1 ms step only when the controller answered (DONE); default: real "
               "time (the wall clock paces the plant, servos reply to each command at once)");
  app.add_option("--time-scale", o->time_scale,
                 "real time: wall time per plant time, integer (run felis-fw with the same "
                 "--time-scale); for hosts too slow for the physics at 1x")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--reply-rate-hz", o->reply_rate_hz,
                 "real time: servo replies streamed at this rate (a divisor of 1000: like the "
                 "in-process loop); 0 = a reply only to each command, as a bare MIT servo")
      ->capture_default_str()
      ->check(CLI::IsMember({0, 1, 2, 4, 5, 8, 10, 20, 25, 40, 50, 100, 125, 200, 250, 500, 1000}));
  app.add_flag_callback(
      "--no-warm-up", [o]() { o->warm_up = false; },
      "real time: skip the throwaway drop flown before the clock starts (it lets a "
      "code-translating host such as QEMU TCG translate the physics first)");
  app.add_option("--max-time-s", o->max_time_s,
                 "end the run (CONTROL end) at this plant time, s; 0 = at the end of the drop")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--drop-fraction", o->faults.drop_fraction,
                 "drop this fraction of the plant's IMU and reply frames (deterministic from "
                 "--seed and the frame)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--latency-ms", o->faults.latency_ms,
                 "real time: delay the plant's IMU and reply frames by this much, ms plant time")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--silence-servo", o->faults.silence_servo,
                 "servo 1 or 2 stops replying from --silence-at-s")
      ->check(CLI::Range(1, 2));
  app.add_flag("--silence-imu", o->faults.silence_imu, "the IMU stops sending from --silence-at-s");
  CLI::Option* at = app.add_option("--silence-at-s", o->faults.silence_at_s,
                                   "plant time (s) from which the silenced device is quiet")
                        ->check(CLI::Range(0.0, 60.0));
  app.add_option("--log", o->log_path, "candump -L log of every frame");
  app.add_option("--hello-timeout", o->hello_timeout_s, "s to wait for the controller")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600));
  return [&common, o, at]() {
    CheckFaultOptions(*o, at->count() > 0);
    o->faults.seed = o->seed;
    const sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    const PlantRun r = o->lockstep ? RunLockstep(params, *o) : RunRealTime(params, *o);
    nlohmann::json j = LandingJson(r.landing);  // the same object `felis drop --json` prints
    j["psi0_deg"] = o->psi0_deg;
    j["theta0_deg"] = o->theta0_deg;
    j["seed"] = o->seed;
    std::printf("%s\n", j.dump().c_str());
    nlohmann::json bus = r.bus;
    bus["cut_short"] = r.cut_short;
    bus["faults"] = {{"drop_fraction", o->faults.drop_fraction},
                     {"latency_ms", o->faults.latency_ms},
                     {"silence_servo", o->faults.silence_servo},
                     {"silence_imu", o->faults.silence_imu},
                     {"silence_at_s", o->faults.silence_at_s}};
    std::printf("%s\n", nlohmann::json{{"bus", bus}}.dump().c_str());
    return r.cut_short || r.landing.landed ? 0 : 2;
  };
}

}  // namespace felis::tools
