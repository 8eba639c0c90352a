// SPDX-License-Identifier: MIT
// The physical bound of a drop: search over open-loop action sequences (one of the 25 actions
// per policy period, the last held) in the same plant, by beam search over the periods followed
// by coordinate-descent refinement. The best landing found bounds from above the tilt that the
// best possible controller with these actions achieves from that drop (trajectory optimisation
// plays this role for the MIT Mini Cheetah in Kurtz et al. 2022).
#pragma once

#include <functional>
#include <vector>

#include "felis/sim/plant.hpp"
#include "felis/sim/work_pool.hpp"

namespace felis::sim {

struct PlanConfig {
  int beam = 6;           // prefixes kept per period
  int refine_sweeps = 1;  // coordinate-descent passes over the best sequence
  // Sequences flown besides the beam's (felis eval --bound gives what the policies did, so the
  // bound never ends above a landing a policy showed possible). The refinement runs from the
  // beam's best and from each seed, and the best of all is the result.
  std::vector<std::vector<int>> seeds;
};

struct PlanResult {
  std::vector<int> actions;
  LandingReport landing;
  long evaluations = 0;
};

// Lower is better: the tilt, with a penalty for not landing on a foot first.
double PlanCost(const LandingReport& landing);

// Flies every sequence (open loop, host PD) on the pool; results in input order.
std::vector<LandingReport> EvaluateSequences(const RobotParams& params, const DropSetup& setup,
                                             const std::vector<std::vector<int>>& sequences,
                                             WorkPool& pool);

// Coordinate descent from `start` (its actions and their landing): each sweep tries all actions
// at each period in turn and keeps any improvement. evaluations grows by what it flew;
// on_batch(n) after each batch of n flights.
PlanResult RefineSequence(const RobotParams& params, const DropSetup& setup, PlanResult start,
                          int sweeps, WorkPool& pool,
                          const std::function<void(long)>& on_batch = {});

// progress(done, total) is called from the calling thread after each batch.
PlanResult PlanDrop(const RobotParams& params, const DropSetup& setup, const PlanConfig& cfg,
                    WorkPool& pool, const std::function<void(long, long)>& progress = {});

}  // namespace felis::sim
