// SPDX-License-Identifier: MIT
// The left-right mirror Sarsa learns from (symmetry.hpp): its index maps against the bins by
// hand, and the physics it assumes, checked in the plant.
#include "felis/sim/symmetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "felis/sim/open_loop.hpp"
#include "felis/sim/state_spaces.hpp"
#include "felis/sim/trainer.hpp"
#include "felis/sim/variation.hpp"

namespace felis::sim {
namespace {

const std::vector<double> kLevels = {-90, -45, 0, 45, 90};

TEST(Mirror, ExtendedStateBinsMapByHand) {
  // psi 16, psi near upright 8, theta 2, joint 1 5, joint 2 5
  const fw::StateSpace s = ExtendedStateSpace();
  const Mirror m(s, kLevels);
  auto index = [](int psi, int fine, int theta, int j1, int j2) {
    return static_cast<uint32_t>((((psi * 8 + fine) * 2 + theta) * 5 + j1) * 5 + j2);
  };
  // psi bin b = [-180 + 22.5 b, ...) mirrors to 15 - b, the fine psi bin f = [-22.5 + 5.625 f,
  // ...) to 7 - f, joint 2 bin j (centred on level j) to 4 - j; theta and joint 1 stay.
  EXPECT_EQ(m.State(index(0, 0, 1, 3, 0)), index(15, 7, 1, 3, 4));
  EXPECT_EQ(m.State(index(7, 1, 0, 0, 1)), index(8, 6, 0, 0, 3));
  EXPECT_EQ(m.State(index(4, 2, 1, 2, 2)), index(11, 5, 1, 2, 2));
  for (uint32_t i = 0; i < fw::NumStates(s); ++i) ASSERT_EQ(m.State(m.State(i)), i) << i;
  // Action = level1 * 5 + level2: servo 2's level l becomes 4 - l.
  EXPECT_EQ(m.Action(0), 4);
  EXPECT_EQ(m.Action(7), 7);
  EXPECT_EQ(m.Action(23), 21);
}

TEST(Mirror, FeatureValuesMapToTheMirroredBin) {
  // Through the firmware's quantizer: the mirror of the bin of v is the bin of -v.
  const fw::StateSpace s = ExtendedStateSpace();
  const Mirror m(s, kLevels);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    fw::FeatureVector f, g;
    for (int i = 0; i < s.num_dims; ++i) {
      int32_t v = static_cast<int32_t>(rng());
      if (v == INT32_MIN) v = 0;  // its negation does not exist
      f.Set(s.dim[i].feature, v);
      g.Set(s.dim[i].feature, MirrorNegates(s.dim[i].feature) ? -v : v);
    }
    ASSERT_EQ(m.State(fw::StateIndex(s, f)), fw::StateIndex(s, g)) << trial;
  }
}

TEST(Mirror, AsymmetricBinsAreRefused) {
  fw::StateSpace s = ExtendedStateSpace();
  s.dim[4].lo += 1 << 20;  // joint 2 bins no longer straddle zero evenly
  EXPECT_THROW(Mirror(s, kLevels), std::invalid_argument);
  s = ExtendedStateSpace();
  s.dim[2].lo += 1 << 20;  // theta does not change sign: its bins may be anything
  EXPECT_NO_THROW(Mirror(s, kLevels));
  EXPECT_THROW(Mirror(ExtendedStateSpace(), {-90, -45, 0, 45, 80}), std::invalid_argument);
}

// The physics behind it: a drop and its mirror (roll -psi0, servo 2's levels mirrored) land
// mirrored, within what servo 2's 3 mm lateral offset allows.
TEST(Mirror, MirroredDropsLandMirrored) {
  const RobotParams p = DefaultRobotParams();
  const fw::StateSpace s = ExtendedStateSpace();
  const Mirror m(s, p.controller.action_levels_deg);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    const double psi0 = std::uniform_real_distribution<double>(-180, 180)(rng);
    const double theta0 = std::uniform_real_distribution<double>(-15, 15)(rng);
    std::vector<int> a, mirrored;
    for (int k = 0; k < 9; ++k) {
      a.push_back(static_cast<int>(rng() % 25));
      mirrored.push_back(m.Action(static_cast<uint16_t>(a.back())));
    }
    const LandingReport r = RunOpenLoopDrop(p, {psi0, theta0, 1}, a);
    const LandingReport rm = RunOpenLoopDrop(p, {-psi0, theta0, 1}, mirrored);
    // Measured while writing this: differences up to 2.3 deg for sequences this random.
    EXPECT_NEAR(rm.psi_deg, -r.psi_deg, 3.0) << trial;
    EXPECT_NEAR(rm.theta_deg, r.theta_deg, 3.0) << trial;
    EXPECT_NEAR(rm.tilt_deg, r.tilt_deg, 3.0) << trial;
  }
}

// With cfg.mirror each episode also updates its mirror image: the entries one episode changes
// are those it changes without the mirror, plus their mirrors.
TEST(Mirror, TrainerUpdatesTheMirroredEntriesToo) {
  const RobotParams p = DefaultRobotParams();
  SarsaConfig cfg;
  cfg.alpha = 0.5;
  cfg.q_init = 0.0;
  cfg.episodes = 1;
  cfg.batch = 1;
  const fw::StateSpace s = ExtendedStateSpace();
  auto changed = [&](bool mirror) {
    SarsaConfig c = cfg;
    c.mirror = mirror;
    Trainer t(p, c, s, [](uint64_t) { return PostureDeg{120.0, 5.0}; });
    ThreadPool pool(1);
    t.RunRound(pool);
    std::set<size_t> out;
    for (size_t i = 0; i < t.q().q.size(); ++i) {
      if (t.q().q[i] != 0.0) out.insert(i);
    }
    return out;
  };
  const std::set<size_t> plain = changed(false);
  ASSERT_FALSE(plain.empty());
  const Mirror m(s, p.controller.action_levels_deg);
  std::set<size_t> expected = plain;
  for (size_t i : plain) {
    expected.insert(size_t{m.State(static_cast<uint32_t>(i / 25))} * 25 +
                    m.Action(static_cast<uint16_t>(i % 25)));
  }
  EXPECT_GT(expected.size(), plain.size());
  EXPECT_EQ(changed(true), expected);
}

}  // namespace
}  // namespace felis::sim
