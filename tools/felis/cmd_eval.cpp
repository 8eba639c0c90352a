// SPDX-License-Identifier: MIT
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "eval_bound.hpp"
#include "fault_option.hpp"
#include "felis/sim/evaluation.hpp"
#include "felis/sim/file_read.hpp"
#include "felis/sim/planner.hpp"
#include "felis/sim/sarsa.hpp"
#include "felis/sim/variation.hpp"
#include "initial_conditions.hpp"
#include "landing_json.hpp"
#include "policy_load.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "run_control.hpp"

namespace felis::tools {
namespace {

struct EvalOptions {
  std::string policy = "paper", initial = "grid", noise = "on", fault;
  uint64_t seed = 1;
  double randomize_pct = 0;
  int threads = 0;
  bool json = false;
  bool bound = false;
  std::string checkpoint;                        // --bound's checkpoint file
  std::vector<std::string> bound_seed_policies;  // their actions seed the bound's search too
  // Beam 1 (225 sequences), the policy's own actions, then one refinement sweep (225) from the
  // beam's best and one from each flown sequence: about 680 sequences per case with no
  // --bound-seed.
  sim::PlanConfig plan{1, 1, {}};
};

sim::RobotParams CaseParams(const sim::RobotParams& p, const EvalOptions& o, uint64_t case_seed) {
  const sim::RobotParams r = sim::RandomizeParams(p, o.randomize_pct, case_seed);
  return o.noise == "off" ? sim::WithoutSensorNoise(r) : r;
}

std::vector<int> ActionsOf(const sim::Flight& flight) {
  std::vector<int> actions;
  for (const sim::PolicyDecision& d : flight.decisions) actions.push_back(d.action);
  return actions;
}

}  // namespace

CommandAction AddEvalCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<EvalOptions>();
  app.add_option("--policy", o->policy, "paper, extended or a policy file")->capture_default_str();
  app.add_option("--initial", o->initial,
                 "FILE (psi_deg,theta_deg per line), grid, random:N, sphere:N or "
                 "rollgrid:STEP (roll 0..180 x pitch -90..90 deg by STEP: every drop "
                 "orientation, the negative rolls being mirror images)")
      ->capture_default_str();
  app.add_option("--seed", o->seed, "seed of the initial conditions and sensor noise")
      ->capture_default_str();
  app.add_option("--noise", o->noise, "IMU noise and bias")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--randomize", o->randomize_pct, "randomize masses and servo figures by +-PCT %")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--threads", o->threads,
                 "worker threads (per MPI rank under mpirun; default: all cores); the result "
                 "does not depend on it")
      ->check(CLI::Range(1, 256));
  app.add_flag("--bound", o->bound,
               "also search each case's physical bound (felis plan in the case's robot) and "
               "report the policy's gap to it");
  app.add_option("--bound-seed", o->bound_seed_policies,
                 "with --bound: also fly this policy (paper, extended or a file; repeatable) on "
                 "each case and start the search from its actions as well, so the bound is at "
                 "least as good as every policy compared")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);  // repeatable, one value each
  app.add_option("--beam", o->plan.beam, "with --bound: beam width of the search")
      ->capture_default_str()
      ->check(CLI::Range(1, 200));
  app.add_option("--refine", o->plan.refine_sweeps, "with --bound: refinement sweeps")
      ->capture_default_str()
      ->check(CLI::Range(0, 10));
  app.add_option("--checkpoint", o->checkpoint,
                 "with --bound: save each case's bound in FILE as it is found; the same command "
                 "run again skips the cases FILE holds (a FILE of other settings is refused)");
  AddFaultOption(app, &o->fault);
  app.add_flag("--json", o->json, "print the cases and a summary as JSON");
  return [&common, o]() {
    if (!o->bound_seed_policies.empty() && !o->bound) {
      throw std::runtime_error("--bound-seed needs --bound");
    }
    if (!o->checkpoint.empty() && !o->bound) throw std::runtime_error("--checkpoint needs --bound");
    const sim::FaultSchedule faults = FaultOfOption(o->fault);
    // Every case flies with the faults (its own seed draws the lost frames); the bound's
    // open-loop search has no controller and no bus, so none apply to it.
    sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    params.faults = faults;
    const sim::Policy policy = LoadPolicyFile(o->policy, params);
    std::vector<sim::Policy> seed_policies;  // loaded before any flying: a bad file fails fast
    for (const std::string& name : o->bound_seed_policies) {
      seed_policies.push_back(LoadPolicyFile(name, params));
    }
    const std::vector<sim::PostureDeg> cases = InitialConditions(o->initial, o->seed);
    const auto pool = MakeWorkPool(o->threads);
    const auto started = std::chrono::steady_clock::now();
    // Every policy flies the same cases in the same robots (same case seeds).
    auto fly = [&](const sim::Policy& p, const std::string& label) {
      Progress progress(label, static_cast<long>(cases.size()));
      long done = 0;
      std::vector<sim::Flight> out = sim::FlyCases(
          cases, o->seed, p, [&](uint64_t case_seed) { return CaseParams(params, *o, case_seed); },
          *pool, [&]() { progress.Update(++done); });
      progress.Finish();
      return out;
    };
    const std::vector<sim::Flight> flights = fly(policy, "eval");
    std::vector<std::vector<sim::Flight>> seed_flights;
    for (size_t k = 0; k < seed_policies.size(); ++k) {
      seed_flights.push_back(fly(seed_policies[k], "fly " + o->bound_seed_policies[k]));
    }
    // The bound of each case: the open-loop search in the same robot (randomized as the case);
    // sensor noise does not matter to it (open loop).
    std::vector<double> bounds, gaps;
    if (o->bound) {
      InstallStopSignals();
      BoundJob job{cases, {}, {}, {}, o->plan, {}, o->checkpoint};
      for (size_t i = 0; i < cases.size(); ++i) {
        job.case_seeds.push_back(sim::CaseSeed(o->seed, i));  // the robot case i flew
        job.robots.push_back(CaseParams(params, *o, job.case_seeds.back()));
        // What the policy did is a candidate too: the best controller does at least as well.
        job.seeds.push_back({ActionsOf(flights[i])});
        for (const auto& other : seed_flights) job.seeds.back().push_back(ActionsOf(other[i]));
      }
      job.fingerprint_extra = sim::ReadWholeFile(common.robot_params_path, "robot file") +
                              "|noise " + o->noise + "|randomize " +
                              std::to_string(o->randomize_pct);
      bounds = SearchBounds(job, *pool);
      for (size_t i = 0; i < cases.size(); ++i) {
        gaps.push_back(sim::ScoredTiltDeg(flights[i].landing) - bounds[i]);
      }
    }
    ReportBalance(*pool, SecondsSince(started));
    // A case that never landed counts as tilt 180 deg in every summary (sim::ScoredTiltDeg),
    // and in not_landed; its own row shows no tilt.
    std::vector<double> tilts;
    int on_feet = 0, not_landed = 0;
    nlohmann::json jcases = nlohmann::json::array();
    for (size_t i = 0; i < cases.size(); ++i) {
      const sim::LandingReport& r = flights[i].landing;
      const nlohmann::json landing = LandingJson(r);
      tilts.push_back(sim::ScoredTiltDeg(r));
      on_feet += r.on_feet ? 1 : 0;
      not_landed += r.landed ? 0 : 1;
      jcases.push_back({{"psi0_deg", cases[i].psi_deg},
                        {"theta0_deg", cases[i].theta_deg},
                        {"psi_deg", landing["psi_deg"]},
                        {"theta_deg", landing["theta_deg"]},
                        {"tilt_deg", landing["tilt_deg"]},
                        {"on_feet", r.on_feet},
                        {"landed", r.landed}});
      if (o->bound) jcases.back()["bound_tilt_deg"] = bounds[i];
    }
    nlohmann::json summary = {{"n", cases.size()},
                              {"fault", sim::FaultSpecText(faults)},
                              {"on_feet_rate", on_feet / static_cast<double>(cases.size())},
                              {"not_landed", not_landed},
                              {"median_tilt_deg", sim::Percentile(tilts, 0.5)},
                              {"p95_tilt_deg", sim::Percentile(tilts, 0.95)}};
    if (o->bound) {
      summary["median_bound_tilt_deg"] = sim::Percentile(bounds, 0.5);
      summary["median_gap_deg"] = sim::Percentile(gaps, 0.5);  // median over cases of tilt - bound
    }
    if (o->json) {
      std::printf("%s\n", nlohmann::json({{"cases", jcases}, {"summary", summary}}).dump().c_str());
      return 0;
    }
    if (faults.Any()) std::printf("fault %s\n", sim::FaultSpecText(faults).c_str());
    std::printf("policy %s\n%10s %10s | %9s %9s %9s %8s%s\n", policy.origin.c_str(), "psi0 deg",
                "theta0 deg", "psi deg", "theta deg", "tilt deg", "on feet",
                o->bound ? "  bound deg" : "");
    for (size_t i = 0; i < cases.size(); ++i) {
      const sim::LandingReport& r = flights[i].landing;
      if (r.landed) {
        std::printf("%10.1f %10.1f | %9.1f %9.1f %9.1f %8s", cases[i].psi_deg, cases[i].theta_deg,
                    r.psi_deg, r.theta_deg, r.tilt_deg, r.on_feet ? "yes" : "no");
      } else {
        std::printf("%10.1f %10.1f | %29s %8s", cases[i].psi_deg, cases[i].theta_deg,
                    "never touched the ground", "no");
      }
      if (o->bound) std::printf(" %10.1f", bounds[i]);
      std::printf("\n");
    }
    std::printf("n = %zu, on its feet %d (%.0f %%), median tilt %.1f deg, p95 %.1f deg\n",
                cases.size(), on_feet, 100.0 * on_feet / static_cast<double>(cases.size()),
                sim::Percentile(tilts, 0.5), sim::Percentile(tilts, 0.95));
    if (not_landed > 0) {
      std::printf(
          "%d never touched the ground within drop.max_fall_s = %.1f s: counted as tilt "
          "%.0f deg\n",
          not_landed, params.drop.max_fall_s, sim::kNotLandedTiltDeg);
    }
    if (o->bound) {
      std::printf("median bound %.1f deg, median gap to the bound %.1f deg\n",
                  sim::Percentile(bounds, 0.5), sim::Percentile(gaps, 0.5));
    }
    return 0;
  };
}

}  // namespace felis::tools
