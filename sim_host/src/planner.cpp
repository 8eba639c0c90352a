// SPDX-License-Identifier: MIT
#include "felis/sim/planner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <thread>

#include "felis/sim/open_loop.hpp"

namespace felis::sim {

double PlanCost(const LandingReport& landing) {
  if (!landing.landed) return 1e6;
  return landing.tilt_deg + (landing.on_feet ? 0.0 : 10.0);
}

std::vector<LandingReport> EvaluateSequences(const RobotParams& params, const DropSetup& setup,
                                             const std::vector<std::vector<int>>& sequences,
                                             int threads) {
  std::vector<LandingReport> out(sequences.size());
  std::atomic<size_t> next{0};
  auto work = [&]() {
    for (size_t i = next++; i < sequences.size(); i = next++) {
      out[i] = RunOpenLoopDrop(params, setup, sequences[i]);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return out;
}

PlanResult PlanDrop(const RobotParams& params, const DropSetup& setup, const PlanConfig& cfg,
                    const std::function<void(long, long)>& progress) {
  const int actions = params.ActionCount();
  // Decisions that can matter: one per policy period of the unactuated fall time.
  const LandingReport still = RunOpenLoopDrop(params, setup, {});
  const int periods =
      std::max(1, static_cast<int>(std::ceil(still.fall_time_s / params.drop.policy_dt_s)));
  const long total = static_cast<long>(periods) * cfg.beam * actions +
                     static_cast<long>(cfg.seeds.size()) +
                     static_cast<long>(cfg.refine_sweeps) * periods * actions;
  PlanResult best;
  best.landing = still;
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
    const std::vector<LandingReport> r = EvaluateSequences(params, setup, candidates, cfg.threads);
    best.evaluations += static_cast<long>(candidates.size());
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
      best.actions = candidates[order[0]];
      best.landing = r[order[0]];
    }
    if (progress) progress(best.evaluations, total);
  }
  if (!cfg.seeds.empty()) {
    const std::vector<LandingReport> r = EvaluateSequences(params, setup, cfg.seeds, cfg.threads);
    best.evaluations += static_cast<long>(cfg.seeds.size());
    for (size_t i = 0; i < r.size(); ++i) {
      if (PlanCost(r[i]) < best_cost) {
        best_cost = PlanCost(r[i]);
        best.actions = cfg.seeds[i];
        best.landing = r[i];
      }
    }
  }
  for (int sweep = 0; sweep < cfg.refine_sweeps && !best.actions.empty(); ++sweep) {
    for (size_t k = 0; k < best.actions.size(); ++k) {
      std::vector<std::vector<int>> candidates;
      for (int a = 0; a < actions; ++a) {
        candidates.push_back(best.actions);
        candidates.back()[k] = a;
      }
      const std::vector<LandingReport> r =
          EvaluateSequences(params, setup, candidates, cfg.threads);
      best.evaluations += static_cast<long>(candidates.size());
      for (int a = 0; a < actions; ++a) {
        if (PlanCost(r[a]) < best_cost) {
          best_cost = PlanCost(r[a]);
          best.actions = candidates[a];
          best.landing = r[a];
        }
      }
      if (progress) progress(best.evaluations, total);
    }
  }
  return best;
}

}  // namespace felis::sim
