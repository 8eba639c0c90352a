// SPDX-License-Identifier: MIT
// Sarsa training driver: rounds of episodes flown by the firmware controller in the plant, on
// a WorkPool (threads, processes), with results independent of the pool (sarsa.hpp).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "felis/sim/policy_file.hpp"
#include "felis/sim/sarsa.hpp"
#include "felis/sim/symmetry.hpp"
#include "felis/sim/work_pool.hpp"

namespace felis::sim {

// Initial orientation of an episode from its seed.
using InitialSampler = std::function<PostureDeg(uint64_t episode_seed)>;
// The robot of an episode from its seed (randomization); default: the nominal robot.
using ParamsSampler = std::function<RobotParams(const RobotParams& nominal, uint64_t episode_seed)>;

class Trainer {
 public:
  Trainer(const RobotParams& params, const SarsaConfig& cfg, const fw::StateSpace& space,
          InitialSampler sampler, ParamsSampler params_sampler = {});

  // Continues from a checkpoint: the table and the episodes already done.
  void Restore(QFunction q, std::vector<EpisodeResult> history);
  // Runs the next round (cfg.batch episodes, fewer at the end) on the pool; the updates follow
  // in episode order, so the result does not depend on the pool.
  void RunRound(WorkPool& pool);
  bool finished() const { return episodes_done() >= cfg_.episodes; }
  int episodes_done() const { return static_cast<int>(history_.size()); }

  const QFunction& q() const { return q_; }
  const std::vector<EpisodeResult>& history() const { return history_; }
  const SarsaConfig& config() const { return cfg_; }
  // The greedy policy exported in the firmware format.
  std::vector<uint8_t> ExportTable() const;

 private:
  EpisodeResult RunEpisode(int episode, std::vector<Step>* steps) const;

  RobotParams params_;
  SarsaConfig cfg_;
  QFunction q_;
  InitialSampler sampler_;
  ParamsSampler params_sampler_;
  std::optional<Mirror> mirror_;  // with cfg.mirror
  Policy shape_;  // a table with the state space and levels (values unused while training)
  std::vector<EpisodeResult> history_;
};

}  // namespace felis::sim
