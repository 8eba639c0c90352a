// SPDX-License-Identifier: MIT
// Rollout policy improvement (rollout.hpp): the table step against samples worked by hand, and
// the rollouts' prediction against the improved table flown in the plant.
#include "felis/sim/rollout.hpp"

#include <gtest/gtest.h>

#include <string>

#include "felis/sim/closed_loop.hpp"
#include "felis/sim/symmetry.hpp"
#include "felis/sim/variation.hpp"

namespace felis::sim {
namespace {

RobotParams Robot() {
  return LoadRobotParams(DefaultRobotParamsPath());
}

std::vector<uint16_t> Argmax(const Policy& p) {
  std::vector<uint16_t> a(p.table.num_states);
  for (uint32_t s = 0; s < p.table.num_states; ++s) a[s] = fw::ArgmaxAction(p.table, s);
  return a;
}

TEST(Rollout, CostIsTheCappedTiltWithTheOffFeetPenalty) {
  LandingReport l;
  EXPECT_EQ(RolloutCostDeg(l), 100.0);  // never landed
  l.landed = true;
  l.tilt_deg = 7.5;
  EXPECT_EQ(RolloutCostDeg(l), 17.5);
  l.on_feet = true;
  EXPECT_EQ(RolloutCostDeg(l), 7.5);
  l.tilt_deg = 170;
  EXPECT_EQ(RolloutCostDeg(l), 90.0);
}

// One state seen twice: action b beats the table's by 4 deg on average (6 and 2), action c by
// 2 deg. With margin 3 the state moves to b (and its mirror image to b's); with margin 4.5, or
// with more samples required than there are, nothing moves. No other row changes.
TEST(Rollout, ImproveMovesOnlyTheArgmaxTheSamplesJustify) {
  const RobotParams robot = Robot();
  const Policy base = LoadPolicy("extended", robot);
  const std::vector<uint16_t> before = Argmax(base);
  const Mirror mirror(base.table.space, robot.controller.action_levels_deg);
  // A state whose mirror image is another state that the table flies as its mirror image (the
  // mirrored samples then say the same there).
  uint32_t s = 0;
  while (mirror.State(s) == s || before[mirror.State(s)] != mirror.Action(before[s])) ++s;
  const uint16_t own = before[s];
  const uint16_t b = static_cast<uint16_t>((own + 7) % 25),
                 c = static_cast<uint16_t>((own + 3) % 25);
  RolloutDrop d;
  for (double gain_b : {6.0, 2.0}) {
    RolloutSample smp{s, own, std::vector<double>(25, 20.0)};
    smp.cost_deg[b] = 20.0 - gain_b;
    smp.cost_deg[c] = 18.0;
    d.samples.push_back(smp);
  }
  RolloutConfig cfg;
  cfg.margin_deg = 3.0;
  cfg.min_samples = 2;
  ImproveStats st;
  const Policy moved =
      PolicyFromBytes(ImproveTable(base, {d}, cfg, robot.controller, &st), "moved", robot);
  EXPECT_EQ(st.states_sampled, 2);
  EXPECT_EQ(st.states_changed, 2);
  std::vector<uint16_t> want = before;
  want[s] = b;
  want[mirror.State(s)] = mirror.Action(b);
  EXPECT_EQ(Argmax(moved), want);

  cfg.margin_deg = 4.5;
  const Policy kept =
      PolicyFromBytes(ImproveTable(base, {d}, cfg, robot.controller, &st), "kept", robot);
  EXPECT_EQ(st.states_changed, 0);
  EXPECT_EQ(Argmax(kept), before);
  cfg.margin_deg = 3.0;
  cfg.min_samples = 3;
  ImproveTable(base, {d}, cfg, robot.controller, &st);
  EXPECT_EQ(st.states_changed, 0);
  cfg.min_samples = 2;
  cfg.mirror = false;
  ImproveTable(base, {d}, cfg, robot.controller, &st);
  EXPECT_EQ(st.states_sampled, 1);
  EXPECT_EQ(st.states_changed, 1);
}

// The rollouts predict what the firmware will do: change only the state of the drop's last
// decision to the action its sample rates best, and the improved table flown in the plant
// lands that drop exactly as the rollout did (same start, robot and noise; the decisions before
// are the table's, after there are none).
TEST(Rollout, ImprovedTableLandsAsTheRolloutPredicted) {
  const RobotParams nominal = Robot();
  // The Sarsa table, the one improvement starts from (the committed `extended` is already
  // improved). Drop 6 of felis improve --seed 1: from (psi, theta) = (-155.7, 5.5) deg it lands
  // at 18.6 deg; its last decision's state occurs once, and another action there lands better.
  const Policy table =
      LoadPolicy(std::string(FELIS_SOURCE_DIR) + "/config/policies/extended-sarsa.qtab", nominal);
  const uint64_t seed = EpisodeSeed(1, 6);
  const PostureDeg p = RandomOrientation(seed);
  const RobotParams robot = RandomizeParams(nominal, kExtendedRandomizePct, seed);
  const DropSetup setup{p.psi_deg, p.theta_deg, seed};
  const RolloutDrop d = SampleDrop(robot, setup, table);
  ASSERT_GE(d.samples.size(), 5u);  // ~0.9 s of fall at 0.1 s per decision
  const RolloutSample& last = d.samples.back();
  for (size_t k = 0; k + 1 < d.samples.size(); ++k) {
    ASSERT_NE(d.samples[k].state, last.state) << "the last decision's state recurs: pick a seed";
  }
  EXPECT_EQ(last.cost_deg[last.action], RolloutCostDeg(d.landing));
  uint16_t best = 0;
  for (uint16_t a = 1; a < 25; ++a) {
    if (last.cost_deg[a] < last.cost_deg[best]) best = a;
  }
  ASSERT_NE(best, last.action) << "the table's last action is already the best: pick a seed";
  RolloutDrop only{d.psi0_deg, d.theta0_deg, d.landing, {last}};
  RolloutConfig one;
  one.mirror = false;
  one.min_samples = 1;
  one.margin_deg = 0;
  const Policy better = PolicyFromBytes(
      ImproveTable(table, {only}, one, nominal.controller, nullptr), "better", nominal);
  const Flight f = FlyClosedLoop(robot, setup, better);
  EXPECT_EQ(f.decisions.back().action, best);
  EXPECT_EQ(RolloutCostDeg(f.landing), last.cost_deg[best]);
  EXPECT_LT(RolloutCostDeg(f.landing), RolloutCostDeg(d.landing));
}

}  // namespace
}  // namespace felis::sim
