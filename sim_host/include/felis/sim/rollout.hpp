// SPDX-License-Identifier: MIT
// Rollout policy improvement of a learnt table (felis improve): Monte-Carlo policy iteration
// on the firmware's own state index (Bertsekas & Tsitsiklis, "Neuro-Dynamic Programming", 1996,
// sec. 6.1.2 and 6.2; the rollout estimate of Q as in Lagoudakis & Parr, "Reinforcement Learning
// as Classification", ICML 2003).
//
// Per drop of an iteration (a training draw: start, robot, IMU noise from the drop's seed) the
// firmware flies the current table; then, for every decision k and every other action a, the
// same drop is flown again with a forced at decision k and the table's argmax everywhere else.
// Each decision gives one sample: the landing cost of all actions in the state it was in. After
// the iteration's drops, a state's argmax moves to the action of least mean cost when at least
// cfg.min_samples samples saw it and the gain over the table's action exceeds cfg.margin_deg;
// every other state keeps its action. Sarsa's values say which action looked best while it
// explored; the rollouts measure what each action gives under the greedy table that flies.
#pragma once

#include <cstdint>
#include <vector>

#include "felis/sim/trainer.hpp"

namespace felis::sim {

struct RolloutConfig {
  uint64_t seed = 1;
  int drops = 200;          // drops per iteration
  int iterations = 1;       // improvement steps, each with fresh drops under the improved table
  int min_samples = 2;      // samples of a state (mirror images count) before it may change
  double margin_deg = 3.0;  // mean cost gain over the table's action needed to change it
  bool mirror = true;       // a sample also counts for its left-right mirror image
};

// What a landing costs a rollout, deg: the tilt (capped at 90), + 10 off its feet; 100 if it
// never lands. The planner's cost with a cap, so one bad landing cannot outweigh a state's others.
double RolloutCostDeg(const LandingReport& landing);

struct RolloutSample {
  uint32_t state = 0;            // the firmware's state index at the decision
  uint16_t action = 0;           // the table's action there
  std::vector<double> cost_deg;  // per action: RolloutCostDeg of the drop with it forced
};

struct RolloutDrop {
  double psi0_deg = 0, theta0_deg = 0;
  LandingReport landing;               // the table's own flight
  std::vector<RolloutSample> samples;  // one per decision, in order
};

// One drop's samples: the table flies it (robot: the drop's robot, noise included), then once
// more per decision and per other action, with that action forced there.
RolloutDrop SampleDrop(const RobotParams& robot, const DropSetup& setup, const Policy& policy);

struct ImproveStats {
  int states_sampled = 0;  // states with at least one sample (mirror images included)
  int states_changed = 0;
};

// One improvement step: the table with the argmax moved where the samples say (above). Only
// each row's argmax is kept meaningful: the chosen action gets the row's maximum raw + 1.
std::vector<uint8_t> ImproveTable(const Policy& policy, const std::vector<RolloutDrop>& drops,
                                  const RolloutConfig& cfg, const ControllerParams& controller,
                                  ImproveStats* stats);

class RolloutImprover {
 public:
  // `policy_bytes`: the table to improve (validated against params).
  RolloutImprover(const RobotParams& params, const RolloutConfig& cfg,
                  std::vector<uint8_t> policy_bytes, InitialSampler sampler,
                  ParamsSampler params_sampler);

  // Continues from a checkpoint: the iteration, its base table, the drops it has done, and the
  // finished iterations' drops (landings) and stats.
  void Restore(int iteration, std::vector<uint8_t> policy_bytes, std::vector<RolloutDrop> drops,
               std::vector<RolloutDrop> history, std::vector<ImproveStats> stats);
  // Flies the next `count` drops of the iteration on the pool (results do not depend on it or on
  // `count`); when the iteration is complete, improves the table and starts the next.
  void RunRound(int count, WorkPool& pool);

  bool finished() const { return iteration_ >= cfg_.iterations; }
  int iteration() const { return iteration_; }
  int drops_done() const { return static_cast<int>(drops_.size()); }  // in this iteration
  long total_drops_done() const {
    return static_cast<long>(iteration_) * cfg_.drops + drops_done();
  }
  const RolloutConfig& config() const { return cfg_; }
  const std::vector<uint8_t>& table() const { return policy_.bytes; }  // the current base
  const std::vector<RolloutDrop>& drops() const { return drops_; }
  const std::vector<ImproveStats>& stats() const { return stats_; }  // per finished iteration
  // Every finished iteration's drops' own landings (the learning curve), in order.
  const std::vector<RolloutDrop>& history() const { return history_; }

 private:
  RolloutDrop FlyDrop(int index) const;

  RobotParams params_;
  RolloutConfig cfg_;
  Policy policy_;
  InitialSampler sampler_;
  ParamsSampler params_sampler_;
  int iteration_ = 0;
  std::vector<RolloutDrop> drops_;
  std::vector<ImproveStats> stats_;
  std::vector<RolloutDrop> history_;  // landings only (samples dropped)
};

}  // namespace felis::sim
