// SPDX-License-Identifier: MIT
// The HAL seam: hal::Runner over a CRTP board and over the VirtualBoard adapter.
#include "felis/hal/runner.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "felis/hal/board.hpp"
#include "felis/hal/interfaces.hpp"
#include "synthetic_table.hpp"

namespace felis::hal {
namespace {

// A board that feeds an upside-down held IMU and records what it is sent.
class FakeBoard : public BoardBase<FakeBoard> {
 public:
  uint32_t NowUsImpl() { return now_us; }
  bool PollImuImpl(fw::ImuSample* out) {
    if (!imu_alive) return false;
    out->accel_raw[2] = -512;
    out->timestamp_us = now_us;
    return true;
  }
  bool PollServoImpl(int index, fw::ServoFeedback* out) {
    out->angle = fw::BinaryAngle::FromDegrees(index == 0 ? 10 : 0);
    out->timestamp_us = now_us;
    return true;
  }
  void SendServoImpl(int index, const fw::ServoCommand& cmd) { sent.push_back({index, cmd}); }
  void PublishImpl(const fw::Telemetry& t) { telemetry.push_back(t); }

  uint32_t now_us = 1000;
  bool imu_alive = true;
  struct Sent {
    int index;
    fw::ServoCommand cmd;
  };
  std::vector<Sent> sent;
  std::vector<fw::Telemetry> telemetry;
};

TEST(RunnerTest, DrivesTheControllerThroughACrtpBoard) {
  const auto table = test::ConstantPaperTable(12);
  fw::Controller c(fw::DefaultControllerConfig());
  ASSERT_EQ(c.Start(table.data(), table.size()), fw::QTableError::kOk);
  FakeBoard board;
  Runner<FakeBoard> runner(board, c);
  for (int i = 0; i < 40; ++i) {
    runner.Tick();
    board.now_us += 1000;
  }
  EXPECT_EQ(board.telemetry.size(), 40u);  // telemetry every tick
  ASSERT_EQ(board.sent.size(), 4u);        // ticks 0 and 20, two servos each
  EXPECT_EQ(board.sent[0].index, 0);
  EXPECT_EQ(board.sent[1].index, 1);
  EXPECT_TRUE(board.sent[0].cmd.enabled);
  EXPECT_LT(board.sent[0].cmd.velocity_rad_s.raw(), 0);  // 10 deg above the neutral target
  EXPECT_EQ(board.telemetry.back().phase, fw::Phase::kHeld);
  EXPECT_TRUE(c.estimator().initialized());
  // The IMU goes silent: fault, and the safe command is sent on every tick.
  board.imu_alive = false;
  board.sent.clear();
  for (int i = 0; i < 15; ++i) {
    runner.Tick();
    board.now_us += 1000;
  }
  EXPECT_EQ(board.telemetry.back().phase, fw::Phase::kFault);
  ASSERT_GE(board.sent.size(), 8u);
  EXPECT_FALSE(board.sent.back().cmd.enabled);
  EXPECT_EQ(board.sent.back().cmd.velocity_rad_s.raw(), 0);
}

class Clk : public Clock {
 public:
  uint32_t NowUs() override { return t += 1000; }
  uint32_t t = 0;
};
class Imu : public ImuDevice {
 public:
  bool Poll(fw::ImuSample* out) override {
    out->accel_raw[2] = 512;
    out->timestamp_us = clock->t;
    return true;
  }
  Clk* clock = nullptr;
};
class Servos : public ServoBus {
 public:
  bool PollFeedback(int, fw::ServoFeedback* out) override {
    out->timestamp_us = clock->t;
    return true;
  }
  void Send(int, const fw::ServoCommand&) override { ++sends; }
  Clk* clock = nullptr;
  int sends = 0;
};
class Sink : public TelemetrySink {
 public:
  void Publish(const fw::Telemetry& t) override { last = t; }
  fw::Telemetry last;
};

TEST(RunnerTest, VirtualBoardAdaptsTheAbstractInterfaces) {
  const auto table = test::ConstantPaperTable(12);
  fw::Controller c(fw::DefaultControllerConfig());
  ASSERT_EQ(c.Start(table.data(), table.size()), fw::QTableError::kOk);
  Clk clk;
  Imu imu;
  imu.clock = &clk;
  Servos servos;
  servos.clock = &clk;
  Sink sink;
  VirtualBoard board(clk, imu, servos, &sink);
  Runner<VirtualBoard> runner(board, c);
  for (int i = 0; i < 21; ++i) runner.Tick();
  EXPECT_EQ(servos.sends, 4);
  EXPECT_EQ(sink.last.tick, 20u);
  EXPECT_EQ(sink.last.phase, fw::Phase::kHeld);
  // On its feet: psi and theta near 0.
  EXPECT_LT(std::abs(sink.last.psi.Signed()), 1 << 16);
}

}  // namespace
}  // namespace felis::hal
