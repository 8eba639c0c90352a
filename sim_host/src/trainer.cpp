// SPDX-License-Identifier: MIT
#include "felis/sim/trainer.hpp"

#include <algorithm>
#include <thread>

#include "felis/sim/closed_loop.hpp"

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

void Trainer::RunRound(int threads) {
  const int first = episodes_done();
  const int n = std::min(cfg_.batch, cfg_.episodes - first);
  if (n <= 0) return;
  std::vector<EpisodeResult> results(static_cast<size_t>(n));
  std::vector<std::vector<Step>> steps(static_cast<size_t>(n));
  auto work = [&](int worker, int workers) {
    for (int i = worker; i < n; i += workers) results[i] = RunEpisode(first + i, &steps[i]);
  };
  const int workers = std::max(1, std::min(threads, n));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w, workers);
  work(0, workers);
  for (auto& t : pool) t.join();
  for (int i = 0; i < n; ++i) {  // episode order: independent of the thread count
    SarsaUpdate(cfg_, steps[i], results[i].reward, &q_, results[i].epsilon);
    if (mirror_)
      SarsaUpdate(cfg_, mirror_->Episode(steps[i]), results[i].reward, &q_, results[i].epsilon);
    history_.push_back(results[i]);
  }
}

std::vector<uint8_t> Trainer::ExportTable() const {
  return ExportPolicy(q_.space, q_.q, params_.controller);
}

}  // namespace felis::sim
