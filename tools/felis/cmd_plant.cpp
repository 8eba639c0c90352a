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
#include "drop_options.hpp"
#include "plant_options.hpp"
#include "plant_run.hpp"

namespace felis::tools {

CommandAction AddPlantCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<PlantOptions>();
  auto drop = std::make_shared<DropOptions>();
  auto iface = std::make_shared<std::string>();
  app.add_option("--can", *iface, "CAN interface (e.g. vcan0)")->required();
  AddDropOptions(app, drop.get(), /*json_flag=*/false);  // the landing is always JSON here
  drop->json = true;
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
  CLI::Option* at = AddPlantOptions(app, o.get());
  app.add_option("--latency-ms", o->fault_flags.latency_ms,
                 "delay the plant's IMU and reply frames by this much, ms plant time (lockstep: "
                 "by whole 1 ms steps, rounded up); as --fault latency=MS")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0))
      ->excludes(app.get_option("--fault"));
  return [&common, o, drop, iface, at]() {
    CheckPlantOptions(o.get(), at);
    o->drop = DropSetupOf(*drop);
    o->fault_seed = drop->seed;
    const sim::RobotParams params = DropParams(common, *drop);
    const std::unique_ptr<PlantLink> link = OpenSocketCanLink(*iface);
    const PlantRun r =
        o->lockstep ? RunLockstep(params, *o, *link) : RunRealTime(params, *o, *link);
    PrintLanding(r.landing, *drop, params);  // the same object `felis drop --json` prints
    nlohmann::json bus = r.bus;
    bus["cut_short"] = r.cut_short;
    const FaultFlags& ff = o->fault_flags;
    bus["faults"] = {
        {"spec", sim::FaultSpecText(o->faults)}, {"drop_fraction", o->faults.frame_loss},
        {"latency_ms", o->faults.latency_ms},    {"silence_servo", ff.silence_servo},
        {"silence_imu", ff.silence_imu},         {"silence_at_s", ff.silence_at_s}};
    std::printf("%s\n", nlohmann::json{{"bus", bus}}.dump().c_str());
    return r.cut_short || r.landing.landed ? 0 : 2;
  };
}

}  // namespace felis::tools
