// SPDX-License-Identifier: MIT
#include "plant_options.hpp"

namespace felis::tools {

CLI::Option* AddPlantOptions(CLI::App& app, PlantOptions* o) {
  FaultFlags* f = &o->fault_flags;
  app.add_option("--log", o->log_path, "candump -L log of every frame");
  app.add_option("--hello-timeout", o->hello_timeout_s, "s to wait for the controller")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600));
  app.add_option("--max-time-s", o->max_time_s,
                 "end the run (CONTROL end) at this plant time, s; 0 = at the end of the drop")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  CLI::Option* spec = app.add_option(
      "--fault", f->spec,
      "faults of the plant's devices, as felis drop/eval --fault: none, or comma-separated "
      "servo1@T, servo2@T, imu@T (silent from plant time T s, or @release), loss=F (frame "
      "loss, deterministic from --seed), latency=MS");
  app.add_option("--drop-fraction", f->drop_fraction,
                 "drop this fraction of the plant's IMU and reply frames (deterministic from "
                 "--seed and the frame); as --fault loss=F")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.99))
      ->excludes(spec);
  app.add_option("--silence-servo", f->silence_servo,
                 "servo 1 or 2 stops replying from --silence-at-s")
      ->check(CLI::Range(1, 2))
      ->excludes(spec);
  app.add_flag("--silence-imu", f->silence_imu, "the IMU stops sending from --silence-at-s")
      ->excludes(spec);
  return app
      .add_option("--silence-at-s", f->silence_at_s,
                  "plant time (s) from which the silenced device is quiet")
      ->check(CLI::Range(0.0, 60.0))
      ->excludes(spec);
}

void CheckPlantOptions(PlantOptions* o, const CLI::Option* silence_at) {
  const FaultFlags& f = o->fault_flags;
  const bool silencing = f.silence_imu || f.silence_servo != 0;
  const bool at_given = silence_at->count() > 0;
  if (silencing && !at_given)
    throw CLI::ValidationError("--silence-servo/--silence-imu need --silence-at-s T");
  if (at_given && !silencing)
    throw CLI::ValidationError("--silence-at-s needs --silence-servo N or --silence-imu");
  if (o->lockstep && o->time_scale != 1)
    throw CLI::ValidationError("--time-scale applies to real time only");
  if (!f.spec.empty()) {
    try {
      o->faults = sim::ParseFaultSpec(f.spec);
    } catch (const sim::FaultSpecError& e) {
      throw CLI::ValidationError("--fault: " + std::string(e.what()));
    }
    return;
  }
  sim::FaultSchedule s;
  s.frame_loss = f.drop_fraction;
  s.latency_ms = f.latency_ms;
  const sim::Silence quiet{true, false, f.silence_at_s};
  if (f.silence_servo != 0) s.of(sim::ServoDevice(f.silence_servo - 1)) = quiet;
  if (f.silence_imu) s.of(sim::FaultDevice::kImu) = quiet;
  o->faults = s;
}

}  // namespace felis::tools
