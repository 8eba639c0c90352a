// SPDX-License-Identifier: MIT
#include "drop_options.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "felis/sim/variation.hpp"
#include "landing_json.hpp"

namespace felis::tools {

void AddDropOptions(CLI::App& app, DropOptions* o, bool json_flag) {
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
  app.add_option("--seed", o->seed, "seed of the IMU bias and noise and of --randomize")
      ->capture_default_str();
  app.add_option("--noise", o->noise,
                 "IMU noise and bias (off: an ideal IMU, as the paper's simulator)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--randomize", o->randomize_pct,
                 "randomize masses and servo figures by +-PCT % (as felis eval --randomize), "
                 "drawn from --seed")
      ->check(CLI::Range(0.0, 50.0));
  if (json_flag) app.add_flag("--json", o->json, "print the landing as one JSON object");
}

sim::RobotParams DropParams(const CommonOptions& common, const DropOptions& o) {
  // Each override is checked as the file's own value is (same range, an error naming the
  // option and the key).
  std::vector<sim::ParamOverride> overrides;
  if (o.height->count() > 0) overrides.push_back({"drop.height_m", o.height_m, "--height"});
  if (o.gravity->count() > 0) {
    overrides.push_back({"drop.gravity_m_s2", o.gravity_m_s2, "--gravity"});
  }
  if (o.dt->count() > 0) overrides.push_back({"drop.physics_dt_s", o.dt_s, "--dt"});
  sim::RobotParams p = sim::LoadRobotParams(common.robot_params_path, overrides);
  if (o.randomize_pct > 0) p = sim::RandomizeParams(p, o.randomize_pct, o.seed);
  return o.noise == "off" ? sim::WithoutSensorNoise(p) : p;
}

sim::DropSetup DropSetupOf(const DropOptions& o) {
  return {o.psi0_deg, o.theta0_deg, o.seed};
}

int PrintLanding(const sim::LandingReport& r, const DropOptions& o,
                 const sim::RobotParams& params) {
  if (o.json) {
    nlohmann::json j = LandingJson(r);
    j["psi0_deg"] = o.psi0_deg;
    j["theta0_deg"] = o.theta0_deg;
    j["seed"] = o.seed;
    std::printf("%s\n", j.dump().c_str());
    return r.landed ? 0 : 2;
  }
  std::printf("drop from psi0 = %.1f deg, theta0 = %.1f deg, %.2f m, g = %.4f m/s^2\n", o.psi0_deg,
              o.theta0_deg, params.drop.height_m, params.drop.gravity_m_s2);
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
  return r.landed ? 0 : 2;
}

}  // namespace felis::tools
