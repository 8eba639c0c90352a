// SPDX-License-Identifier: MIT
// The firmware flies the plant (hal/sim), and Sarsa training is deterministic and resumable.
#include <gtest/gtest.h>

#include <cmath>

#include "felis/sim/closed_loop.hpp"
#include "felis/sim/trainer.hpp"

namespace felis::sim {
namespace {

// A paper-space table whose every row prefers `action`.
Policy ConstantPolicy(const RobotParams& p, int action) {
  QFunction q = MakeQFunction(fw::PaperStateSpace(), p.ActionCount());
  for (uint32_t s = 0; s < q.num_states; ++s) q.at(s, static_cast<uint16_t>(action)) = 1.0;
  return PolicyFromBytes(ExportPolicy(q.space, q.q, p.controller), "constant", p);
}

TEST(ClosedLoop, FirmwareReleasesDecidesEveryPolicyPeriodAndLands) {
  const RobotParams p = DefaultRobotParams();
  const Policy neutral = ConstantPolicy(p, 12);  // (0, 0) deg: the unlearned robot
  const Flight f = FlyClosedLoop(p, {180.0, 0.0, 1}, neutral);
  ASSERT_TRUE(f.released);
  ASSERT_TRUE(f.landing.landed);
  EXPECT_EQ(f.final_phase, fw::Phase::kLanded);  // the firmware saw the impact
  // 0.90 s of fall at one decision per 0.1 s, the first at release.
  EXPECT_GE(f.decisions.size(), 9u);
  EXPECT_LE(f.decisions.size(), 10u);
  for (const auto& d : f.decisions) EXPECT_EQ(d.action, 12);
  EXPECT_GT(f.landing.tilt_deg, 175.0);  // holding still, it lands on its back
  // The first decision: the firmware's state for upside down, level: psi bin of 180 deg is the
  // edge bin 0 ([-180, -168.75)) or 31; theta bin 16 ([0, 11.25)) or 15.
  const uint32_t s0 = f.decisions.front().state;
  EXPECT_TRUE(s0 / 32 == 0 || s0 / 32 == 31) << s0;
  EXPECT_TRUE(s0 % 32 == 15 || s0 % 32 == 16) << s0;
}

TEST(ClosedLoop, ASweepingPolicyRollsTheRobot) {
  const RobotParams p = DefaultRobotParams();
  const Flight still = FlyClosedLoop(p, {180.0, 0.0, 1}, ConstantPolicy(p, 12));
  const Flight bent = FlyClosedLoop(p, {180.0, 0.0, 1}, ConstantPolicy(p, 24));
  EXPECT_GT(std::abs(still.landing.psi_deg), 175.0);
  // Bending to (+90, +90) and holding twists the halves: the front body turns measurably.
  EXPECT_GT(std::abs(std::abs(bent.landing.psi_deg) - 180.0) + std::abs(bent.landing.theta_deg),
            5.0);
}

TEST(ClosedLoop, CorruptOrMisfittingPolicyIsRefused) {
  const RobotParams p = DefaultRobotParams();
  QFunction q = MakeQFunction(fw::PaperStateSpace(), p.ActionCount());
  std::vector<uint8_t> bytes = ExportPolicy(q.space, q.q, p.controller);
  std::vector<uint8_t> bad = bytes;
  bad[100] ^= 0x01;
  try {
    PolicyFromBytes(bad, "bad.qtab", p);
    FAIL() << "accepted a corrupt table";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
  }
  RobotParams other = p;
  other.controller.action_levels_deg = {-60.0, -30.0, 0.0, 30.0, 60.0};
  EXPECT_THROW(PolicyFromBytes(bytes, "levels.qtab", other), std::runtime_error);
  bytes.resize(bytes.size() - 1);
  EXPECT_THROW(PolicyFromBytes(bytes, "short.qtab", p), std::runtime_error);
}

SarsaConfig SmallConfig() {
  SarsaConfig c;
  c.episodes = 12;
  c.batch = 4;
  c.seed = 42;
  return c;
}

Trainer MakeTrainer(const SarsaConfig& c) {
  return Trainer(DefaultRobotParams(), c, fw::PaperStateSpace(), [](uint64_t) {
    return PostureDeg{180.0, 0.0};
  });
}

TEST(Sarsa, SameSeedSameTableWhateverTheThreadCount) {
  ThreadPool pool1(1), pool2(2);
  Trainer one = MakeTrainer(SmallConfig()), two = MakeTrainer(SmallConfig());
  while (!one.finished()) one.RunRound(pool1);
  while (!two.finished()) two.RunRound(pool2);
  EXPECT_EQ(one.q().q, two.q().q);
  EXPECT_EQ(one.ExportTable(), two.ExportTable());
  EXPECT_NE(one.q().q, MakeTrainer(SmallConfig()).q().q);  // it learnt something
  SarsaConfig other = SmallConfig();
  other.seed = 43;
  Trainer three = MakeTrainer(other);
  while (!three.finished()) three.RunRound(pool2);
  EXPECT_NE(one.q().q, three.q().q);
}

TEST(Sarsa, ResumeGivesTheUninterruptedResult) {
  ThreadPool pool1(1), pool2(2);
  Trainer straight = MakeTrainer(SmallConfig());
  while (!straight.finished()) straight.RunRound(pool2);
  Trainer first = MakeTrainer(SmallConfig());
  first.RunRound(pool2);  // "interrupted" after one round
  Trainer resumed = MakeTrainer(SmallConfig());
  resumed.Restore(first.q(), first.history());
  while (!resumed.finished()) resumed.RunRound(pool1);
  EXPECT_EQ(straight.q().q, resumed.q().q);
}

TEST(Sarsa, UpdateIsTheSarsaRule) {
  SarsaConfig c;
  c.alpha = 0.5;
  c.gamma = 0.9;
  QFunction q = MakeQFunction(fw::PaperStateSpace(), 25);
  q.at(7, 3) = 0.4;
  SarsaUpdate(c, {{5, 1}, {7, 3}}, 1.0, &q);
  EXPECT_DOUBLE_EQ(q.at(5, 1), 0.5 * (0.9 * 0.4));        // r = 0, bootstraps on Q(s', a')
  EXPECT_DOUBLE_EQ(q.at(7, 3), 0.4 + 0.5 * (1.0 - 0.4));  // terminal: the landing reward
}

TEST(Sarsa, LambdaReturnMixesBootstrapAndLandingReward) {
  SarsaConfig c;
  c.alpha = 1.0;
  c.gamma = 0.9;
  c.lambda = 0.5;
  QFunction q = MakeQFunction(fw::PaperStateSpace(), 25);
  q.at(7, 3) = 0.4;
  q.at(9, 2) = 0.2;
  SarsaUpdate(c, {{5, 1}, {7, 3}, {9, 2}}, 1.0, &q);
  // Backwards by hand: G2 = 1; G1 = 0.9 (0.5 * 0.2 + 0.5 * 1) = 0.54;
  // G0 = 0.9 (0.5 * 0.4 + 0.5 * 0.54) = 0.423 (Q values from before the episode).
  EXPECT_DOUBLE_EQ(q.at(9, 2), 1.0);
  EXPECT_DOUBLE_EQ(q.at(7, 3), 0.9 * (0.5 * 0.2 + 0.5 * 1.0));
  EXPECT_DOUBLE_EQ(q.at(5, 1), 0.9 * (0.5 * 0.4 + 0.5 * (0.9 * (0.5 * 0.2 + 0.5 * 1.0))));
  c.lambda = 1.0;  // Monte Carlo: every decision takes the discounted landing reward
  SarsaUpdate(c, {{11, 0}, {12, 0}}, 1.0, &q);
  EXPECT_DOUBLE_EQ(q.at(11, 0), 0.9);
}

TEST(Sarsa, ExpectedSarsaBootstrapsOnTheEpsilonGreedyMean) {
  SarsaConfig c;
  c.alpha = 1.0;
  c.gamma = 1.0;
  c.expected = true;
  QFunction q = MakeQFunction(fw::PaperStateSpace(), 4);
  q.at(7, 0) = 0.2;  // the action taken at s' (exploring)
  q.at(7, 2) = 1.0;  // the greedy one
  SarsaUpdate(c, {{5, 1}, {7, 0}}, 0.5, &q, 0.2);
  // (1 - 0.2) * 1.0 + 0.2 * (0.2 + 0 + 1.0 + 0) / 4 = 0.86, not Q(s', a') = 0.2
  EXPECT_DOUBLE_EQ(q.at(5, 1), 0.8 * 1.0 + 0.2 * 1.2 / 4);
}

TEST(Sarsa, PriorActionIsTheGreedyChoiceOfUnvisitedStates) {
  const QFunction q = MakeQFunction(fw::PaperStateSpace(), 25, 1.4, 12);
  for (uint32_t s : {0u, 500u, q.num_states - 1}) {
    EXPECT_EQ(q.Greedy(s), 12);
    EXPECT_DOUBLE_EQ(q.at(s, 0), 1.4);
  }
  EXPECT_EQ(MakeQFunction(fw::PaperStateSpace(), 25, 1.4).Greedy(3), 0);  // no prior: lowest index
  EXPECT_THROW(MakeQFunction(fw::PaperStateSpace(), 25, 0.0, 25), std::invalid_argument);
}

TEST(Sarsa, RewardsScoreTheLanding) {
  LandingReport l;
  l.landed = true;
  l.on_feet = true;
  l.psi_deg = -3.0;
  l.theta_deg = 6.0;
  l.tilt_deg = 7.0;
  // The paper's critic: 1 - (3 + 6 + 7) / 270, + 0.5 on its feet; theta0 plays no part.
  EXPECT_DOUBLE_EQ(EpisodeReward(RewardKind::kLanding, l, 12.0), 1.5 - 16.0 / 270.0);
  EXPECT_DOUBLE_EQ(EpisodeReward(RewardKind::kLanding, l, 0.0), LandingReward(l));
  // Excess tilt: only what exceeds |theta0| costs, 1/45 per degree; below it is a bonus.
  EXPECT_DOUBLE_EQ(EpisodeReward(RewardKind::kExcessTilt, l, -7.0), 1.5);
  EXPECT_DOUBLE_EQ(EpisodeReward(RewardKind::kExcessTilt, l, 2.5), 1.5 - 4.5 / 45.0);
  EXPECT_GT(EpisodeReward(RewardKind::kExcessTilt, l, 9.0), 1.5);
  l.on_feet = false;
  EXPECT_DOUBLE_EQ(EpisodeReward(RewardKind::kExcessTilt, l, 7.0), 1.0);
  l.landed = false;  // never landed: -1 whatever the angles
  EXPECT_DOUBLE_EQ(EpisodeReward(RewardKind::kExcessTilt, l, 7.0), -1.0);
  EXPECT_DOUBLE_EQ(EpisodeReward(RewardKind::kLanding, l, 7.0), -1.0);
  EXPECT_EQ(RewardFromName(RewardName(RewardKind::kExcessTilt)), RewardKind::kExcessTilt);
  EXPECT_EQ(RewardFromName("landing"), RewardKind::kLanding);
  EXPECT_THROW(RewardFromName("tilt"), std::invalid_argument);
}

}  // namespace
}  // namespace felis::sim
