// SPDX-License-Identifier: MIT
#include "felis/sim/sarsa.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace felis::sim {

double LandingReward(const LandingReport& landing) {
  if (!landing.landed) return -1.0;
  const double r =
      1.0 - (std::fabs(landing.psi_deg) + std::fabs(landing.theta_deg) + landing.tilt_deg) / 270.0;
  return r + (landing.on_feet ? 0.5 : 0.0);
}

double EpisodeReward(RewardKind kind, const LandingReport& landing, double theta0_deg) {
  if (kind == RewardKind::kLanding || !landing.landed) return LandingReward(landing);
  const double r = 1.0 - (landing.tilt_deg - std::fabs(theta0_deg)) / 45.0;
  return r + (landing.on_feet ? 0.5 : 0.0);
}

const char* RewardName(RewardKind kind) {
  return kind == RewardKind::kExcessTilt ? "excess-tilt" : "landing";
}

RewardKind RewardFromName(const std::string& name) {
  if (name == "landing") return RewardKind::kLanding;
  if (name == "excess-tilt") return RewardKind::kExcessTilt;
  throw std::invalid_argument("reward " + name + " is not landing or excess-tilt");
}

uint16_t QFunction::Greedy(uint32_t s) const {
  uint16_t best = 0;
  for (uint16_t a = 1; a < num_actions; ++a) {
    if (at(s, a) > at(s, best)) best = a;
  }
  return best;
}

QFunction MakeQFunction(const fw::StateSpace& space, int num_actions, double q_init,
                        int prior_action) {
  QFunction f;
  f.space = space;
  f.num_states = fw::NumStates(space);
  f.num_actions = static_cast<uint16_t>(num_actions);
  f.q.assign(size_t{f.num_states} * f.num_actions, q_init);
  if (prior_action >= num_actions) {
    throw std::invalid_argument("prior action " + std::to_string(prior_action) + " of " +
                                std::to_string(num_actions));
  }
  if (prior_action >= 0) {
    for (uint32_t s = 0; s < f.num_states; ++s)
      f.at(s, static_cast<uint16_t>(prior_action)) += kPriorBonus;
  }
  return f;
}

namespace {

double ExpectedValue(const QFunction& q, uint32_t s, double epsilon) {
  double sum = 0.0;
  for (uint16_t a = 0; a < q.num_actions; ++a) sum += q.at(s, a);
  return (1.0 - epsilon) * q.at(s, q.Greedy(s)) + epsilon * sum / q.num_actions;
}

}  // namespace

void SarsaUpdate(const SarsaConfig& cfg, const std::vector<Step>& steps, double reward,
                 QFunction* q, double epsilon) {
  if (steps.empty()) return;
  // G_T-1 = R;  G_t = gamma * ((1 - lambda) * Q(s_t+1, a_t+1) + lambda * G_t+1).
  std::vector<double> target(steps.size());
  target.back() = reward;
  for (size_t t = steps.size() - 1; t-- > 0;) {
    const double next_q = cfg.expected ? ExpectedValue(*q, steps[t + 1].state, epsilon)
                                       : q->at(steps[t + 1].state, steps[t + 1].action);
    target[t] = cfg.gamma * ((1.0 - cfg.lambda) * next_q + cfg.lambda * target[t + 1]);
  }
  for (size_t t = 0; t < steps.size(); ++t) {
    double& v = q->at(steps[t].state, steps[t].action);
    v += cfg.alpha * (target[t] - v);
  }
}

double EpsilonAt(const SarsaConfig& cfg, int episode) {
  const double f = cfg.episodes > 1 ? static_cast<double>(episode) / (cfg.episodes - 1) : 1.0;
  return cfg.epsilon_start + (cfg.epsilon_end - cfg.epsilon_start) * std::min(1.0, f);
}

uint64_t EpisodeSeed(uint64_t seed, int episode) {
  // splitmix64 of (seed, episode): well-mixed, reproducible streams.
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(episode) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace felis::sim
