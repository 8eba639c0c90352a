// SPDX-License-Identifier: MIT
// The physical bound: the planner finds an open-loop sequence that rights the robot from
// upside down (DESIGN.md sec. 6: righting from 180 deg is possible at 1 m, g/4), and cannot
// right a robot whose unactuated drop is already a landing on its feet any worse.
#include <gtest/gtest.h>

#include "felis/sim/open_loop.hpp"
#include "felis/sim/planner.hpp"

namespace felis::sim {
namespace {

TEST(Planner, GreedySearchRightsTheRobotFromUpsideDown) {
  const RobotParams p = DefaultRobotParams();
  PlanConfig cfg;
  cfg.beam = 1;
  cfg.refine_sweeps = 0;
  cfg.threads = 2;
  const PlanResult r = PlanDrop(p, {180.0, 0.0, 1}, cfg);
  ASSERT_TRUE(r.landing.landed);
  EXPECT_TRUE(r.landing.on_feet);
  EXPECT_LT(r.landing.tilt_deg, 5.0);
  EXPECT_GE(r.actions.size(), 8u);
  // The bound is a real flight: replaying the sequence gives the same landing, bit for bit.
  const LandingReport replay = RunOpenLoopDrop(p, {180.0, 0.0, 1}, r.actions);
  EXPECT_EQ(replay.tilt_deg, r.landing.tilt_deg);
  // And it is a real improvement on the unactuated robot, which lands on its back.
  EXPECT_GT(RunOpenLoopDrop(p, {180.0, 0.0, 1}, {}).tilt_deg, 170.0);
}

// felis eval --bound seeds the search with what the policy flew: a seed better than the beam's
// best must come out as the bound, so the bound never sits above a landing already shown.
TEST(Planner, ASeedBetterThanTheBeamIsTheResult) {
  const RobotParams p = DefaultRobotParams();
  const DropSetup drop{-61.7, 13.6, 1};
  PlanConfig cfg;
  cfg.beam = 1;
  cfg.refine_sweeps = 1;
  cfg.threads = 2;
  const PlanResult refined = PlanDrop(p, drop, cfg);
  cfg.refine_sweeps = 0;
  const PlanResult greedy = PlanDrop(p, drop, cfg);
  ASSERT_LT(PlanCost(refined.landing), PlanCost(greedy.landing));  // the seed is better
  cfg.seeds = {refined.actions};
  const PlanResult seeded = PlanDrop(p, drop, cfg);
  EXPECT_EQ(seeded.actions, refined.actions);
  EXPECT_EQ(seeded.landing.tilt_deg, refined.landing.tilt_deg);
  EXPECT_EQ(seeded.evaluations, greedy.evaluations + 1);
}

TEST(Planner, EvaluationsAreIndependentOfThreads) {
  const RobotParams p = DefaultRobotParams();
  const std::vector<std::vector<int>> seqs = {{24, 20, 0, 4}, {12}, {3, 7, 11}};
  const auto one = EvaluateSequences(p, {150.0, 5.0, 3}, seqs, 1);
  const auto two = EvaluateSequences(p, {150.0, 5.0, 3}, seqs, 2);
  for (size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(one[i].tilt_deg, two[i].tilt_deg);
}

}  // namespace
}  // namespace felis::sim
