// SPDX-License-Identifier: MIT
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "felis/sim/closed_loop.hpp"
#include "felis/sim/open_loop.hpp"
#include "felis/sim/trace.hpp"
#include "felis/sim/variation.hpp"
#include "landing_json.hpp"
#include "parse_int.hpp"
#include "policy_load.hpp"

namespace felis::tools {
namespace {

struct DropOptions {
  double psi0_deg = 180.0, theta0_deg = 0.0;
  // Replace the parameter file's value when given (CLI11 counts them): no value is "not given".
  double height_m = 0, gravity_m_s2 = 0, dt_s = 0;
  CLI::Option *height = nullptr, *gravity = nullptr, *dt = nullptr;
  std::string actions, trace_path, policy, noise = "on";
  uint64_t seed = 1;
  bool json = false;
};

std::vector<int> ParseActions(const std::string& list) {
  // getline drops a last empty item: "3," would read as "3".
  if (!list.empty() && list.back() == ',') {
    throw std::invalid_argument("--actions: '" + list + "' ends with a comma");
  }
  std::vector<int> actions;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    long a = -1;
    if (!ParseWholeLong(item, &a) || a < -1000000 || a > 1000000) {
      throw std::invalid_argument("--actions: '" + item + "' is not an action index (0..24)");
    }
    actions.push_back(static_cast<int>(a));
  }
  return actions;
}

// The parameter file with the command-line overrides in it: each is checked as the file's own
// value is (same range, an error naming the option and the key).
sim::RobotParams LoadWithOverrides(const CommonOptions& common, const DropOptions& o) {
  std::vector<sim::ParamOverride> overrides;
  if (o.height->count() > 0) overrides.push_back({"drop.height_m", o.height_m, "--height"});
  if (o.gravity->count() > 0)
    overrides.push_back({"drop.gravity_m_s2", o.gravity_m_s2, "--gravity"});
  if (o.dt->count() > 0) overrides.push_back({"drop.physics_dt_s", o.dt_s, "--dt"});
  return sim::LoadRobotParams(common.robot_params_path, overrides);
}

}  // namespace

Runner AddDropCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<DropOptions>();
  app.add_option("--psi0", o->psi0_deg, "initial roll about the long axis, deg (180 = upside down)")
      ->capture_default_str()
      ->check(CLI::Range(-180.0, 180.0));
  app.add_option("--theta0", o->theta0_deg, "initial pitch of the long axis, deg (+ = head up)")
      ->capture_default_str()
      ->check(CLI::Range(-90.0, 90.0));
  o->height = app.add_option("--height", o->height_m,
                             "lowest point above the ground at release, m "
                             "(default: drop.height_m = 1.0)");
  o->gravity = app.add_option("--gravity", o->gravity_m_s2,
                              "gravity, m/s^2 (default: drop.gravity_m_s2 = g/4)");
  o->dt = app.add_option("--dt", o->dt_s, "physics step, s (default: drop.physics_dt_s = 0.0002)");
  app.add_option("--actions", o->actions,
                 "open-loop action indices 0..24, comma separated, one per policy period (0.1 s); "
                 "the last is held. Without it the servos hold neutral (the unlearned robot)");
  app.add_option("--policy", o->policy,
                 "fly the firmware controller with this table: paper, extended or a file")
      ->excludes(app.get_option("--actions"));
  app.add_option("--seed", o->seed, "seed of the IMU bias and noise")->capture_default_str();
  app.add_option("--noise", o->noise,
                 "IMU noise and bias (off: an ideal IMU, as the paper's simulator)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--trace", o->trace_path, "write the 1 kHz time series as CSV to this file");
  app.add_flag("--json", o->json, "print the landing as one JSON object");
  return [&common, o]() {
    const sim::RobotParams loaded = LoadWithOverrides(common, *o);
    const sim::RobotParams params = o->noise == "off" ? sim::WithoutSensorNoise(loaded) : loaded;
    const std::vector<int> actions =
        o->actions.empty() ? std::vector<int>{} : ParseActions(o->actions);
    std::unique_ptr<std::ofstream> trace;
    if (!o->trace_path.empty()) {
      trace = std::make_unique<std::ofstream>(o->trace_path);
      if (!*trace) throw std::runtime_error(o->trace_path + ": cannot write trace");
      *trace << sim::TraceHeader() << "\n";
    }
    sim::PlantObserver observer;
    if (trace) observer = [&trace](const sim::Plant& p) { sim::WriteTraceRow(p, *trace); };
    const sim::DropSetup setup{o->psi0_deg, o->theta0_deg, o->seed};
    sim::LandingReport r;
    if (o->policy.empty()) {
      r = sim::RunOpenLoopDrop(params, setup, actions, observer);
    } else {
      const sim::Policy policy = LoadPolicyFile(o->policy, params);
      r = sim::FlyClosedLoop(params, setup, policy,
                             [&](const sim::Plant& p, const fw::TickOutputs&) {
                               if (observer) observer(p);
                             })
              .landing;
    }
    if (trace && !trace->flush()) throw std::runtime_error(o->trace_path + ": write failed");
    if (o->json) {
      nlohmann::json j = LandingJson(r);
      j["psi0_deg"] = o->psi0_deg;
      j["theta0_deg"] = o->theta0_deg;
      j["seed"] = o->seed;
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("drop from psi0 = %.1f deg, theta0 = %.1f deg, %.2f m, g = %.4f m/s^2\n",
                  o->psi0_deg, o->theta0_deg, params.drop.height_m, params.drop.gravity_m_s2);
      if (!r.landed) {
        std::printf("no ground contact within %.1f s\n", params.drop.max_fall_s);
      } else {
        std::printf(
            "landed after %.3f s on %s: psi = %.1f deg, theta = %.1f deg, tilt = %.1f deg"
            " -> %s\n",
            r.fall_time_s, r.first_contact_box.c_str(), r.psi_deg, r.theta_deg, r.tilt_deg,
            r.on_feet ? "ON ITS FEET" : "not on its feet");
      }
      std::printf("angular momentum drift %.3g kg m^2/s (%.2g %% of the peak body momentum %.3g)\n",
                  r.angmom_drift_kg_m2_s,
                  r.peak_body_angmom_kg_m2_s > 0
                      ? 100.0 * r.angmom_drift_kg_m2_s / r.peak_body_angmom_kg_m2_s
                      : 0.0,
                  r.peak_body_angmom_kg_m2_s);
    }
    return r.landed ? 0 : 2;
  };
}

}  // namespace felis::tools
