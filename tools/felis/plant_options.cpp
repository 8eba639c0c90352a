// SPDX-License-Identifier: MIT
#include "plant_options.hpp"

namespace felis::tools {

CLI::Option* AddPlantOptions(CLI::App& app, PlantOptions* o) {
  app.add_option("--log", o->log_path, "candump -L log of every frame");
  app.add_option("--hello-timeout", o->hello_timeout_s, "s to wait for the controller")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600));
  app.add_option("--max-time-s", o->max_time_s,
                 "end the run (CONTROL end) at this plant time, s; 0 = at the end of the drop")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--drop-fraction", o->faults.drop_fraction,
                 "drop this fraction of the plant's IMU and reply frames (deterministic from "
                 "--seed and the frame)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--silence-servo", o->faults.silence_servo,
                 "servo 1 or 2 stops replying from --silence-at-s")
      ->check(CLI::Range(1, 2));
  app.add_flag("--silence-imu", o->faults.silence_imu, "the IMU stops sending from --silence-at-s");
  return app
      .add_option("--silence-at-s", o->faults.silence_at_s,
                  "plant time (s) from which the silenced device is quiet")
      ->check(CLI::Range(0.0, 60.0));
}

void CheckPlantOptions(const PlantOptions& o, const CLI::Option* silence_at) {
  const FaultOptions& f = o.faults;
  const bool silencing = f.silence_imu || f.silence_servo != 0;
  const bool at_given = silence_at->count() > 0;
  if (silencing && !at_given)
    throw CLI::ValidationError("--silence-servo/--silence-imu need --silence-at-s T");
  if (at_given && !silencing)
    throw CLI::ValidationError("--silence-at-s needs --silence-servo N or --silence-imu");
  if (o.lockstep && f.latency_ms > 0)
    throw CLI::ValidationError(
        "--latency-ms has no effect in --lockstep (the controller waits for each SYNC): "
        "use it in real time");
  if (o.lockstep && o.time_scale != 1)
    throw CLI::ValidationError("--time-scale applies to real time only");
}

}  // namespace felis::tools
