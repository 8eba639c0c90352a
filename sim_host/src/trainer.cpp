// SPDX-License-Identifier: MIT
#include "felis/sim/trainer.hpp"

#include <algorithm>
#include <utility>

#include "felis/sim/closed_loop.hpp"
#include "felis/sim/result_pack.hpp"

namespace felis::sim {
namespace {

// Sarsa's behaviour policy at the firmware's policy tick.
class EpsilonGreedy : public fw::ActionSelector {
 public:
  EpsilonGreedy(const QFunction& q, double epsilon, uint64_t seed, std::vector<Step>* steps)
      : q_(q), epsilon_(epsilon), rng_(seed), steps_(steps) {}
  uint16_t SelectAction(uint32_t state, uint16_t /*greedy*/) override {
    uint16_t a = q_.Greedy(state);
    if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < epsilon_) {
      a = static_cast<uint16_t>(std::uniform_int_distribution<int>(0, q_.num_actions - 1)(rng_));
    }
    steps_->push_back({state, a});
    return a;
  }

 private:
  const QFunction& q_;
  double epsilon_;
  std::mt19937_64 rng_;
  std::vector<Step>* steps_;
};

}  // namespace

Trainer::Trainer(const RobotParams& params, const SarsaConfig& cfg, const fw::StateSpace& space,
                 InitialSampler sampler, ParamsSampler params_sampler)
    : params_(params),
      cfg_(cfg),
      q_(MakeQFunction(space, params.ActionCount(), cfg.q_init, cfg.prior_action)),
      sampler_(std::move(sampler)),
      params_sampler_(std::move(params_sampler)),
      shape_(
          PolicyFromBytes(ExportPolicy(space, q_.q, params.controller), "training table", params)) {
  if (cfg.mirror) mirror_.emplace(space, params.controller.action_levels_deg);
}

void Trainer::Restore(QFunction q, std::vector<EpisodeResult> history) {
  q_ = std::move(q);
  history_ = std::move(history);
}

EpisodeResult Trainer::RunEpisode(int episode, std::vector<Step>* steps) const {
  const uint64_t seed = EpisodeSeed(cfg_.seed, episode);
  const PostureDeg start = sampler_(seed);
  const double epsilon = EpsilonAt(cfg_, episode);
  EpsilonGreedy selector(q_, epsilon, seed ^ 0x5a75a5a5ull, steps);
  const RobotParams robot = params_sampler_ ? params_sampler_(params_, seed) : params_;
  const Flight flight =
      FlyClosedLoop(robot, {start.psi_deg, start.theta_deg, seed}, shape_, {}, &selector);
  return {start.psi_deg, start.theta_deg,
          EpisodeReward(cfg_.reward, flight.landing, start.theta_deg), flight.landing, epsilon};
}

void Trainer::RunRound(WorkPool& pool) {
  const int first = episodes_done();
  const int n = std::min(cfg_.batch, cfg_.episodes - first);
  if (n <= 0) return;
  using Episode = std::pair<EpisodeResult, std::vector<Step>>;
  const std::vector<Episode> done = MapTyped<Episode>(
      pool, static_cast<size_t>(n),
      [&](size_t i) {
        Episode e;
        e.first = RunEpisode(first + static_cast<int>(i), &e.second);
        return e;
      },
      [](const Episode& e, Packer* p) {
        p->Put(e.first.psi0_deg);
        p->Put(e.first.theta0_deg);
        p->Put(e.first.reward);
        Pack(e.first.landing, p);
        p->Put(e.first.epsilon);
        p->PutVector(e.second);
      },
      [](Unpacker* u) {
        Episode e;
        e.first.psi0_deg = u->Get<double>();
        e.first.theta0_deg = u->Get<double>();
        e.first.reward = u->Get<double>();
        e.first.landing = UnpackLanding(u);
        e.first.epsilon = u->Get<double>();
        e.second = u->GetVector<Step>();
        return e;
      });
  for (const auto& [result, steps] : done) {  // episode order: independent of where they ran
    SarsaUpdate(cfg_, steps, result.reward, &q_, result.epsilon);
    if (mirror_) SarsaUpdate(cfg_, mirror_->Episode(steps), result.reward, &q_, result.epsilon);
    history_.push_back(result);
  }
}

std::vector<uint8_t> Trainer::ExportTable() const {
  return ExportPolicy(q_.space, q_.q, params_.controller);
}

}  // namespace felis::sim
