// SPDX-License-Identifier: MIT
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "felis/sim/planner.hpp"
#include "landing_json.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "run_control.hpp"

namespace felis::tools {

CommandAction AddPlanCommand(CLI::App& app, const CommonOptions& common) {
  struct Options {
    double psi0_deg = 180, theta0_deg = 0;
    sim::PlanConfig cfg;
    int threads = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--psi0", o->psi0_deg, "initial roll, deg")
      ->capture_default_str()
      ->check(CLI::Range(-180.0, 180.0));
  app.add_option("--theta0", o->theta0_deg, "initial pitch, deg")
      ->capture_default_str()
      ->check(CLI::Range(-90.0, 90.0));
  app.add_option("--beam", o->cfg.beam, "prefixes kept per policy period")
      ->capture_default_str()
      ->check(CLI::Range(1, 200));
  app.add_option("--refine", o->cfg.refine_sweeps, "coordinate-descent sweeps")
      ->capture_default_str()
      ->check(CLI::Range(0, 10));
  app.add_option("--threads", o->threads,
                 "worker threads (per MPI rank under mpirun; default: all cores); the result "
                 "does not depend on it")
      ->check(CLI::Range(1, 256));
  app.add_flag("--json", o->json, "print the result as JSON");
  return [&common, o]() {
    const sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    const auto pool = MakeWorkPool(o->threads);
    const auto started = std::chrono::steady_clock::now();
    std::unique_ptr<Progress> progress;  // created once the search knows its size
    const sim::PlanResult r = sim::PlanDrop(
        params, {o->psi0_deg, o->theta0_deg, 1}, o->cfg, *pool, [&](long done, long total) {
          if (!progress) {
            progress = std::make_unique<Progress>("plan", total);
          }
          progress->Update(done, "sequences flown");
        });
    if (progress) progress->Finish();
    ReportBalance(*pool, SecondsSince(started));
    nlohmann::json seq = r.actions;
    const nlohmann::json landing = LandingJson(r.landing);  // no tilt when it never landed
    if (o->json) {
      std::printf("%s\n", nlohmann::json({{"psi0_deg", o->psi0_deg},
                                          {"theta0_deg", o->theta0_deg},
                                          {"actions", seq},
                                          {"landed", r.landing.landed},
                                          {"psi_deg", landing["psi_deg"]},
                                          {"theta_deg", landing["theta_deg"]},
                                          {"tilt_deg", landing["tilt_deg"]},
                                          {"on_feet", r.landing.on_feet},
                                          {"evaluations", r.evaluations}})
                              .dump()
                              .c_str());
    } else if (!r.landing.landed) {
      std::printf(
          "none of %ld open-loop sequences from (%.1f, %.1f) deg touched the ground within "
          "drop.max_fall_s = %.1f s\n",
          r.evaluations, o->psi0_deg, o->theta0_deg, params.drop.max_fall_s);
    } else {
      std::printf(
          "best of %ld open-loop sequences from (%.1f, %.1f) deg: tilt %.1f deg "
          "(psi %.1f, theta %.1f, %s)\nactions %s\n",
          r.evaluations, o->psi0_deg, o->theta0_deg, r.landing.tilt_deg, r.landing.psi_deg,
          r.landing.theta_deg, r.landing.on_feet ? "on its feet" : "not on its feet",
          seq.dump().c_str());
    }
    if (!r.landing.landed) return 2;  // as felis drop: no landing is no answer
    return 0;
  };
}

}  // namespace felis::tools
