// SPDX-License-Identifier: MIT
#include "felis/sim/rollout.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>

#include "felis/sim/closed_loop.hpp"
#include "felis/sim/result_pack.hpp"
#include "felis/sim/symmetry.hpp"

namespace felis::sim {
namespace {

// The table's argmax at every decision but one, where it commands `action`.
class ForceOneDecision : public fw::ActionSelector {
 public:
  ForceOneDecision(size_t decision, uint16_t action) : decision_(decision), action_(action) {}
  uint16_t SelectAction(uint32_t /*state*/, uint16_t greedy) override {
    return decisions_++ == decision_ ? action_ : greedy;
  }

 private:
  size_t decision_, decisions_ = 0;
  uint16_t action_;
};

constexpr double kInt16Max = 32767.0;

// Drop `index` of `iteration`: its own stream of training draws.
uint64_t DropSeed(const RolloutConfig& cfg, int iteration, int index) {
  return EpisodeSeed(cfg.seed, iteration * cfg.drops + index);
}

}  // namespace

double RolloutCostDeg(const LandingReport& landing) {
  if (!landing.landed) return 100.0;
  return std::min(landing.tilt_deg, 90.0) + (landing.on_feet ? 0.0 : 10.0);
}

std::vector<uint8_t> ImproveTable(const Policy& policy, const std::vector<RolloutDrop>& drops,
                                  const RolloutConfig& cfg, const ControllerParams& controller,
                                  ImproveStats* stats) {
  RequireQValues(policy, "rollout improvement");  // it rebuilds each row from the Q values
  const fw::QTable& t = policy.table;
  const size_t actions = t.num_actions;
  // Per state: samples and summed cost per action, in drop order (so sums are reproducible).
  std::vector<int> count(t.num_states, 0);
  std::vector<double> sum(static_cast<size_t>(t.num_states) * actions, 0.0);
  auto add = [&](uint32_t state, const std::vector<double>& cost, const Mirror* mirror) {
    if (state >= t.num_states || cost.size() != actions) {
      throw std::invalid_argument("rollout sample does not fit the table");
    }
    ++count[state];
    for (size_t a = 0; a < actions; ++a) {
      const size_t to = mirror ? mirror->Action(static_cast<uint16_t>(a)) : a;
      sum[state * actions + to] += cost[a];
    }
  };
  std::optional<Mirror> mirror;
  if (cfg.mirror) mirror.emplace(t.space, controller.action_levels_deg);
  for (const RolloutDrop& d : drops) {
    for (const RolloutSample& s : d.samples) {
      add(s.state, s.cost_deg, nullptr);
      if (mirror) add(mirror->State(s.state), s.cost_deg, &*mirror);
    }
  }
  std::vector<double> q(static_cast<size_t>(t.num_states) * actions);
  for (uint32_t s = 0; s < t.num_states; ++s) {
    for (size_t a = 0; a < actions; ++a) {
      q[s * actions + a] = fw::QValue(t, s, static_cast<uint16_t>(a));
    }
  }
  std::vector<uint16_t> want(t.num_states);
  for (uint32_t s = 0; s < t.num_states; ++s) want[s] = fw::ArgmaxAction(t, s);
  ImproveStats st;
  for (uint32_t s = 0; s < t.num_states; ++s) {
    if (count[s] == 0) continue;
    ++st.states_sampled;
    if (count[s] < cfg.min_samples) continue;
    const double* c = &sum[s * actions];
    const uint16_t current = want[s];
    size_t best = 0;
    for (size_t a = 1; a < actions; ++a) {
      if (c[a] < c[best]) best = a;
    }
    if (best == current || (c[current] - c[best]) / count[s] <= cfg.margin_deg) continue;
    double* row = &q[s * actions];
    const double row_max = *std::max_element(row, row + actions);
    if (row_max + 1.0 <= kInt16Max) {
      row[best] = row_max + 1.0;
    } else {  // no headroom: the others step down instead (only the order within a row matters)
      for (size_t a = 0; a < actions; ++a) row[a] = std::min(row[a], row_max - 1.0);
      row[best] = row_max;
    }
    want[s] = static_cast<uint16_t>(best);
    ++st.states_changed;
  }
  if (stats != nullptr) *stats = st;
  // Raws stay within int16, so the export keeps every row's order (its scale is at most 1 raw
  // per raw); checked, since a silent change elsewhere would fly untested actions.
  std::vector<uint8_t> out = ExportPolicy(t.space, q, controller);
  fw::QTable check;
  if (fw::ParseQTable(out.data(), out.size(), &check) != fw::QTableError::kOk) {
    throw std::logic_error("improved table does not parse");
  }
  for (uint32_t s = 0; s < t.num_states; ++s) {
    if (fw::ArgmaxAction(check, s) != want[s]) {
      throw std::logic_error("export changed the argmax of state " + std::to_string(s));
    }
  }
  return out;
}

RolloutImprover::RolloutImprover(const RobotParams& params, const RolloutConfig& cfg,
                                 std::vector<uint8_t> policy_bytes, InitialSampler sampler,
                                 ParamsSampler params_sampler)
    : params_(params),
      cfg_(cfg),
      policy_(PolicyFromBytes(std::move(policy_bytes), "table to improve", params)),
      sampler_(std::move(sampler)),
      params_sampler_(std::move(params_sampler)) {
  RequireQValues(policy_, "rollout improvement");
  if (cfg.drops < 1 || cfg.iterations < 1 || cfg.min_samples < 1 || !(cfg.margin_deg >= 0)) {
    throw std::invalid_argument("rollout config: drops, iterations, min_samples >= 1, margin >= 0");
  }
}

void RolloutImprover::Restore(int iteration, std::vector<uint8_t> policy_bytes,
                              std::vector<RolloutDrop> drops, std::vector<RolloutDrop> history,
                              std::vector<ImproveStats> stats) {
  policy_ = PolicyFromBytes(std::move(policy_bytes), "checkpoint table", params_);
  RequireQValues(policy_, "rollout improvement");
  iteration_ = iteration;
  drops_ = std::move(drops);
  history_ = std::move(history);
  stats_ = std::move(stats);
}

RolloutDrop SampleDrop(const RobotParams& robot, const DropSetup& setup, const Policy& policy) {
  const Flight own = FlyClosedLoop(robot, setup, policy);
  RolloutDrop d{setup.psi0_deg, setup.theta0_deg, own.landing, {}};
  const double own_cost = RolloutCostDeg(own.landing);
  const uint16_t actions = policy.table.num_actions;
  for (size_t k = 0; k < own.decisions.size(); ++k) {
    RolloutSample s{own.decisions[k].state, own.decisions[k].action,
                    std::vector<double>(actions, own_cost)};
    for (uint16_t a = 0; a < actions; ++a) {
      if (a == s.action) continue;  // the table's own flight, already flown
      ForceOneDecision force(k, a);
      s.cost_deg[a] = RolloutCostDeg(FlyClosedLoop(robot, setup, policy, {}, &force).landing);
    }
    d.samples.push_back(std::move(s));
  }
  return d;
}

RolloutDrop RolloutImprover::FlyDrop(int index) const {
  const uint64_t seed = DropSeed(cfg_, iteration_, index);
  const PostureDeg start = sampler_(seed);
  const RobotParams robot = params_sampler_ ? params_sampler_(params_, seed) : params_;
  return SampleDrop(robot, {start.psi_deg, start.theta_deg, seed}, policy_);
}

void RolloutImprover::RunRound(int count, WorkPool& pool) {
  if (finished()) return;
  const int first = drops_done();
  const int n = std::max(0, std::min(count, cfg_.drops - first));
  std::vector<RolloutDrop> results = MapTyped<RolloutDrop>(
      pool, static_cast<size_t>(n), [&](size_t i) { return FlyDrop(first + static_cast<int>(i)); },
      [](const RolloutDrop& d, Packer* p) { Pack(d, p); }, UnpackRolloutDrop);
  for (auto& r : results) drops_.push_back(std::move(r));
  if (drops_done() < cfg_.drops) return;
  ImproveStats st;
  std::vector<uint8_t> next_table = ImproveTable(policy_, drops_, cfg_, params_.controller, &st);
  stats_.push_back(st);
  for (RolloutDrop& d : drops_) {
    d.samples.clear();
    history_.push_back(std::move(d));
  }
  drops_.clear();
  policy_ = PolicyFromBytes(std::move(next_table), "improved table", params_);
  ++iteration_;
}

}  // namespace felis::sim
