// SPDX-License-Identifier: MIT
#include "felis/sim/planner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "felis/sim/open_loop.hpp"
#include "felis/sim/result_pack.hpp"

namespace felis::sim {

double PlanCost(const LandingReport& landing) {
  if (!landing.landed) return 1e6;
  return landing.tilt_deg + (landing.on_feet ? 0.0 : 10.0);
}

std::vector<LandingReport> EvaluateSequences(const RobotParams& params, const DropSetup& setup,
                                             const std::vector<std::vector<int>>& sequences,
                                             WorkPool& pool) {
  return MapTyped<LandingReport>(
      pool, sequences.size(),
      [&](size_t i) { return RunOpenLoopDrop(params, setup, sequences[i]); },
      [](const LandingReport& r, Packer* p) { Pack(r, p); }, UnpackLanding);
}

PlanResult RefineSequence(const RobotParams& params, const DropSetup& setup, PlanResult start,
                          int sweeps, WorkPool& pool, const std::function<void(long)>& on_batch) {
  const int actions = params.ActionCount();
  double best_cost = PlanCost(start.landing);
  for (int sweep = 0; sweep < sweeps && !start.actions.empty(); ++sweep) {
    for (size_t k = 0; k < start.actions.size(); ++k) {
      std::vector<std::vector<int>> candidates;
      for (int a = 0; a < actions; ++a) {
        candidates.push_back(start.actions);
        candidates.back()[k] = a;
      }
      const std::vector<LandingReport> r = EvaluateSequences(params, setup, candidates, pool);
      start.evaluations += static_cast<long>(candidates.size());
      for (int a = 0; a < actions; ++a) {
        if (PlanCost(r[a]) < best_cost) {
          best_cost = PlanCost(r[a]);
          start.actions = candidates[a];
          start.landing = r[a];
        }
      }
      if (on_batch) on_batch(static_cast<long>(candidates.size()));
    }
  }
  return start;
}

PlanResult PlanDrop(const RobotParams& params, const DropSetup& setup, const PlanConfig& cfg,
                    WorkPool& pool, const std::function<void(long, long)>& progress) {
  const int actions = params.ActionCount();
  // Decisions that can matter: one per policy period of the unactuated fall time.
  const LandingReport still = RunOpenLoopDrop(params, setup, {});
  const int periods =
      std::max(1, static_cast<int>(std::ceil(still.fall_time_s / params.drop.policy_dt_s)));
  const long starts = 1 + static_cast<long>(cfg.seeds.size());
  const long total = static_cast<long>(periods) * cfg.beam * actions +
                     static_cast<long>(cfg.seeds.size()) +
                     starts * cfg.refine_sweeps * periods * actions;
  long evaluations = 0;
  PlanResult beam_best;
  beam_best.landing = still;
  double best_cost = PlanCost(still);
  std::vector<std::vector<int>> beam = {{}};
  for (int k = 0; k < periods; ++k) {
    std::vector<std::vector<int>> candidates;
    for (const auto& prefix : beam) {
      for (int a = 0; a < actions; ++a) {
        candidates.push_back(prefix);
        candidates.back().push_back(a);
      }
    }
    const std::vector<LandingReport> r = EvaluateSequences(params, setup, candidates, pool);
    evaluations += static_cast<long>(candidates.size());
    std::vector<size_t> order(candidates.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return PlanCost(r[a]) < PlanCost(r[b]); });
    beam.clear();
    for (size_t i = 0; i < order.size() && static_cast<int>(beam.size()) < cfg.beam; ++i) {
      beam.push_back(candidates[order[i]]);
    }
    if (PlanCost(r[order[0]]) < best_cost) {
      best_cost = PlanCost(r[order[0]]);
      beam_best.actions = candidates[order[0]];
      beam_best.landing = r[order[0]];
    }
    if (progress) progress(evaluations, total);
  }
  // The refinement starts from the beam's best and from every seed in turn (each descends to its
  // own local optimum; felis eval --bound seeds with the policies compared), best of all wins.
  std::vector<PlanResult> starts_list = {beam_best};
  if (!cfg.seeds.empty()) {
    const std::vector<LandingReport> r = EvaluateSequences(params, setup, cfg.seeds, pool);
    evaluations += static_cast<long>(cfg.seeds.size());
    for (size_t i = 0; i < r.size(); ++i) starts_list.push_back({cfg.seeds[i], r[i], 0});
  }
  PlanResult best;
  best.landing = still;
  best_cost = PlanCost(still);
  for (const PlanResult& s : starts_list) {
    const PlanResult refined =
        RefineSequence(params, setup, s, cfg.refine_sweeps, pool, [&](long n) {
          evaluations += n;
          if (progress) progress(evaluations, total);
        });
    if (PlanCost(refined.landing) < best_cost) {  // ties keep the earlier start
      best_cost = PlanCost(refined.landing);
      best = refined;
    }
  }
  best.evaluations = evaluations;
  return best;
}

}  // namespace felis::sim
