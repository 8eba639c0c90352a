// SPDX-License-Identifier: MIT
// Tabular Sarsa (Sutton & Barto, 2nd ed., sec. 6.4) over the firmware's own state index: the
// learner explores through fw::ActionSelector, so it sees exactly the state the flying
// controller computes from raw IMU counts. Reward only at landing (EpisodeReward below).
//
// Determinism with threads: episodes run in rounds of `batch` episodes that all read the
// table as it was at the round's start; their updates are then applied in episode order. The
// result depends on the seed and the batch size, not on the number of threads.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "felis/fw/state.hpp"
#include "felis/sim/plant.hpp"
#include "felis/sim/posture.hpp"

namespace felis::sim {

// The landing reward (both + 0.5 if on its feet, -1 if it never landed):
//   kLanding (the paper's critic): 1 - (|psi| + |theta| + tilt) / 270 deg;
//   kExcessTilt: 1 - (tilt - |theta0|) / 45 deg. The pitch this body cannot correct (the best
//     landing tilt is about |theta0|: docs/design.md, "What the physics allows") is taken out
//     as a per-episode baseline.
//     theta0 is fixed before the first decision, so under Monte Carlo returns (lambda 1) it
//     shifts every action's value in a state alike and only removes variance; with bootstrapped
//     targets it is close to that, not exact. The slope is 6x kLanding's per degree of tilt.
enum class RewardKind : uint8_t { kLanding, kExcessTilt };

// The defaults are the recipe of the committed paper-mode policy (config/policies/README.md):
// greedy Sarsa (epsilon 0) explores by optimism alone; in the paper's noise-free, deterministic
// fall, alpha = 1 makes each entry the value of what last followed it.
struct SarsaConfig {
  RewardKind reward = RewardKind::kLanding;
  double alpha = 1.0;          // step size
  double gamma = 1.0;          // discount per policy period (0.1 s)
  double lambda = 0.0;         // eligibility-trace decay: 0 is one-step Sarsa, 1 Monte Carlo
  bool expected = false;       // Expected Sarsa: bootstrap on the policy's mean, not a' taken
  double epsilon_start = 0.0;  // exploration, decaying linearly...
  double epsilon_end = 0.0;    // ...to this at the last episode
  double q_init = 1.44;        // initial value of every entry (optimism explores)
  int prior_action = -1;       // if >= 0: starts kPriorBonus above q_init, so unvisited states
                               // command it (the firmware breaks ties by the lowest index)
  bool mirror = false;         // also learn from each episode's mirror image (symmetry.hpp)
  int episodes = 5000;
  int batch = 4;  // episodes per round (see above)
  uint64_t seed = 1;
};

struct EpisodeResult {
  double psi0_deg, theta0_deg;
  double reward;
  LandingReport landing;
  double epsilon;
};

double LandingReward(const LandingReport& landing);  // kLanding
// The reward of an episode that started at pitch theta0_deg.
double EpisodeReward(RewardKind kind, const LandingReport& landing, double theta0_deg);
// "landing" / "excess-tilt" (the --reward values), and back; RewardFromName throws
// std::invalid_argument on another name.
const char* RewardName(RewardKind kind);
RewardKind RewardFromName(const std::string& name);

// The table being learnt: num_states x num_actions doubles, row-major, zero-initialised.
struct QFunction {
  fw::StateSpace space;
  uint32_t num_states = 0;
  uint16_t num_actions = 0;
  std::vector<double> q;
  double& at(uint32_t s, uint16_t a) { return q[size_t{s} * num_actions + a]; }
  double at(uint32_t s, uint16_t a) const { return q[size_t{s} * num_actions + a]; }
  uint16_t Greedy(uint32_t s) const;  // lowest index among ties, as the firmware
};

// Why a prior action: a table's unvisited states otherwise command action 0 (both servos at their
// negative limit), so every change Sarsa tries early in a fall sends the rest of it through new
// states that all bend the body hard. Preferring the centre action (body straight) makes a new
// state mean "stop changing shape", and a change at one decision is judged on its own.
constexpr double kPriorBonus = 1e-3;

QFunction MakeQFunction(const fw::StateSpace& space, int num_actions, double q_init = 0.0,
                        int prior_action = -1);

// One (state, action) decision of an episode.
struct Step {
  uint32_t state;
  uint16_t action;
};

// Applies one episode's updates: the offline lambda-return algorithm (Sutton & Barto, 2nd ed.,
// sec. 12.1 and 12.7), equivalent to Sarsa(lambda) with updates deferred to the episode's end.
// Every decision moves toward its lambda-return, computed backwards from the landing reward with
// the table as it was before the episode; lambda = 0 is the one-step Sarsa target.
// With cfg.expected, the bootstrap is Expected Sarsa's (S&B sec. 6.6): the epsilon-greedy mean
// (1 - epsilon) max_a Q(s', a) + epsilon mean_a Q(s', a), so one exploratory action does not drag
// down the value of the decision before it. epsilon: the episode's exploration.
void SarsaUpdate(const SarsaConfig& cfg, const std::vector<Step>& steps, double reward,
                 QFunction* q, double epsilon = 0.0);

double EpsilonAt(const SarsaConfig& cfg, int episode);

// Seed of episode i: independent streams for exploration, initial state and IMU noise.
uint64_t EpisodeSeed(uint64_t seed, int episode);

}  // namespace felis::sim
