// SPDX-License-Identifier: MIT
// The work pool's contract: outputs in index order whatever the threads, every output reported,
// the lowest-index error thrown, the stop handler run while a batch waits; and the bytes of a
// job's output read back exactly, or refused when they do not hold what is read.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <set>
#include <thread>

#include "felis/sim/result_pack.hpp"
#include "felis/sim/work_pool.hpp"

namespace felis::sim {
namespace {

std::string Square(size_t i) {
  Packer p;
  p.Put<uint64_t>(i * i);
  return p.Take();
}

TEST(WorkPool, OutputsComeInIndexOrderWhateverTheThreads) {
  for (int threads : {1, 2, 7}) {
    ThreadPool pool(threads);
    std::set<size_t> reported;
    const std::vector<std::string> out = pool.Map(
        50,
        [](size_t i) {
          std::this_thread::sleep_for(std::chrono::microseconds((50 - i) * 20));  // late first
          return Square(i);
        },
        [&](size_t i, const std::string& bytes) {
          EXPECT_EQ(bytes, Square(i));
          reported.insert(i);
        });
    ASSERT_EQ(out.size(), 50u);
    for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], Square(i)) << threads;
    EXPECT_EQ(reported.size(), 50u);
    EXPECT_EQ(pool.busy().jobs, 50);
  }
}

TEST(WorkPool, TheLowestIndexErrorIsThrownAfterTheBatch) {
  ThreadPool pool(3);
  std::atomic<int> ran{0};
  try {
    pool.Map(20, [&](size_t i) -> std::string {
      ++ran;
      if (i == 13 || i == 4) throw std::runtime_error("job " + std::to_string(i));
      return Square(i);
    });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 4");
  }
  EXPECT_EQ(ran.load(), 20);  // the batch ran to its end
}

TEST(WorkPool, AStopRequestedWhileWaitingRunsTheHandler) {
  EXPECT_EXIT(
      {
        ThreadPool pool(2);
        std::atomic<bool> stop{false};
        pool.SetStop([&] { return stop.load(); }, [] { std::_Exit(42); });
        pool.Map(4, [&](size_t i) {
          stop = true;  // asked while the jobs still run (they take 10 s)
          std::this_thread::sleep_for(std::chrono::seconds(10));
          return Square(i);
        });
        std::_Exit(0);
      },
      testing::ExitedWithCode(42), "");
}

TEST(ResultPack, AFlightReadsBackBitForBit) {
  Flight f;
  f.landing = {true,          false,  0.612, -3.25, 1e-300, std::nextafter(7.0, 8.0),
               "rear_shin_l", 2.5e-9, 0.0123};
  f.decisions = {{0.1, 77, 3}, {0.15, 1023, 24}};
  f.final_phase = fw::Phase::kLanded;
  f.released = true;
  f.bus.over_bus = true;
  f.bus.frames_lost = 17;
  f.bus.controller_fault_s = 0.25;
  Packer p;
  Pack(f, &p);
  const std::string bytes = p.Take();
  Unpacker u(bytes);
  const Flight g = UnpackFlight(&u);
  u.Done();
  EXPECT_EQ(g.landing.landed, f.landing.landed);
  EXPECT_EQ(g.landing.on_feet, f.landing.on_feet);
  EXPECT_EQ(g.landing.theta_deg, f.landing.theta_deg);
  EXPECT_EQ(g.landing.tilt_deg, f.landing.tilt_deg);
  EXPECT_EQ(g.landing.first_contact_box, "rear_shin_l");
  EXPECT_EQ(g.landing.peak_body_angmom_kg_m2_s, f.landing.peak_body_angmom_kg_m2_s);
  ASSERT_EQ(g.decisions.size(), 2u);
  EXPECT_EQ(g.decisions[1].state, 1023u);
  EXPECT_EQ(g.decisions[1].action, 24);
  EXPECT_EQ(g.final_phase, fw::Phase::kLanded);
  EXPECT_TRUE(g.released);
  EXPECT_TRUE(g.bus.over_bus);
  EXPECT_EQ(g.bus.frames_lost, 17u);
  EXPECT_EQ(g.bus.controller_fault_s, 0.25);
}

TEST(ResultPack, TruncatedOrOverlongBytesAreRefused) {
  RolloutDrop d;
  d.samples.push_back({5, 2, {1.0, 2.0, 3.0}});
  Packer p;
  Pack(d, &p);
  const std::string bytes = p.Take();
  for (size_t cut : {size_t{0}, size_t{7}, bytes.size() - 1}) {
    const std::string part = bytes.substr(0, cut);
    Unpacker u(part);
    EXPECT_THROW(UnpackRolloutDrop(&u), std::runtime_error) << cut;
  }
  const std::string longer = bytes + "x";
  Unpacker u(longer);
  UnpackRolloutDrop(&u);
  EXPECT_THROW(u.Done(), std::runtime_error);
  // A count larger than the bytes left is refused before anything is allocated.
  Packer huge;
  huge.Put<uint64_t>(uint64_t{1} << 60);
  const std::string h = huge.Take();
  Unpacker hu(h);
  EXPECT_THROW(hu.GetVector<double>(), std::runtime_error);
}

}  // namespace
}  // namespace felis::sim
