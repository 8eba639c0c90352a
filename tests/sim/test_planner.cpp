// SPDX-License-Identifier: MIT
// The physical bound: the planner finds an open-loop sequence that rights the robot from
// upside down (docs/design.md, "What the physics allows": righting from 180 deg is possible at 1 m,
// g/4), and cannot right a robot whose unactuated drop is already a landing on its feet any worse.
#include <gtest/gtest.h>

#include "felis/sim/evaluation.hpp"
#include "felis/sim/open_loop.hpp"
#include "felis/sim/planner.hpp"
#include "felis/sim/variation.hpp"

namespace felis::sim {
namespace {

TEST(Planner, GreedySearchRightsTheRobotFromUpsideDown) {
  const RobotParams p = DefaultRobotParams();
  PlanConfig cfg;
  ThreadPool pool(2);
  cfg.beam = 1;
  cfg.refine_sweeps = 0;
  const PlanResult r = PlanDrop(p, {180.0, 0.0, 1}, cfg, pool);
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
  ThreadPool pool(2);
  cfg.beam = 1;
  cfg.refine_sweeps = 1;
  const PlanResult refined = PlanDrop(p, drop, cfg, pool);
  cfg.refine_sweeps = 0;
  const PlanResult greedy = PlanDrop(p, drop, cfg, pool);
  ASSERT_LT(PlanCost(refined.landing), PlanCost(greedy.landing));  // the seed is better
  cfg.seeds = {refined.actions};
  const PlanResult seeded = PlanDrop(p, drop, cfg, pool);
  EXPECT_EQ(seeded.actions, refined.actions);
  EXPECT_EQ(seeded.landing.tilt_deg, refined.landing.tilt_deg);
  EXPECT_EQ(seeded.evaluations, greedy.evaluations + 1);
}

// Each start descends to its own local optimum, so the refinement runs from the beam's best and
// from every seed. The case: random:50 case 47 of `felis eval --randomize 10` (seed 1), its
// robot, and the actions an earlier extended table and the paper table flew there (12 and 71 deg
// as flown). The extended actions are the best start (9.7 deg, better than the beam's), but
// refined they stop at 9.4 deg, where the beam's own best refines to 6.6 deg.
TEST(Planner, RefinementRunsFromEverySeed) {
  const uint64_t case_seed = CaseSeed(1, 47);
  const RobotParams p = RandomizeParams(DefaultRobotParams(), 10.0, case_seed);
  const DropSetup drop{157.58400139070432, 7.205559435675735, case_seed};
  PlanConfig cfg;
  ThreadPool pool(2);
  cfg.beam = 1;
  cfg.refine_sweeps = 1;
  const PlanResult plain = PlanDrop(p, drop, cfg, pool);  // no seeds: refined from the beam's best
  cfg.seeds = {{21, 3, 10, 18, 4, 2, 15, 6, 14}, {21, 23, 3, 2, 2, 0, 12, 1, 12}};
  const PlanResult seeded = PlanDrop(p, drop, cfg, pool);
  cfg.refine_sweeps = 0;
  const PlanResult best_start = PlanDrop(p, drop, cfg, pool);
  ASSERT_EQ(best_start.actions, cfg.seeds[0]);
  const PlanResult from_best_start = RefineSequence(p, drop, best_start, 1, pool);
  EXPECT_LT(plain.landing.tilt_deg, from_best_start.landing.tilt_deg - 2.0);
  EXPECT_EQ(seeded.landing.tilt_deg, plain.landing.tilt_deg);
  EXPECT_EQ(seeded.actions, plain.actions);
}

TEST(Planner, EvaluationsAreIndependentOfThreads) {
  const RobotParams p = DefaultRobotParams();
  const std::vector<std::vector<int>> seqs = {{24, 20, 0, 4}, {12}, {3, 7, 11}};
  ThreadPool pool1(1), pool2(2);
  const auto one = EvaluateSequences(p, {150.0, 5.0, 3}, seqs, pool1);
  const auto two = EvaluateSequences(p, {150.0, 5.0, 3}, seqs, pool2);
  for (size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(one[i].tilt_deg, two[i].tilt_deg);
}

}  // namespace
}  // namespace felis::sim
