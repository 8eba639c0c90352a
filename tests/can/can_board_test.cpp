// SPDX-License-Identifier: MIT
// The portable CAN board (hal/canbus) on the host: unit conversions, the watchdog, and the
// board's protocol over an in-memory frame port whose clock the test drives.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <deque>
#include <vector>

#include "felis/can/ids.hpp"
#include "felis/can/messages.hpp"
#include "felis/can/mit.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/canbus/frame_port.hpp"
#include "felis/hal/canbus/units.hpp"
#include "felis/hal/canbus/watchdog.hpp"

namespace felis::hal::canbus {
namespace {

TEST(Units, AnglesAndRates) {
  // 90 deg = pi/2 rad = 1570796.3 urad; -180 deg = -3141592.7 urad.
  EXPECT_EQ(AngleToUrad(fw::BinaryAngle::FromRaw(0x40000000U)), 1570796);
  EXPECT_EQ(AngleToUrad(fw::BinaryAngle::FromRaw(0x80000000U)), -3141593);
  // 1 rad = 2^32 / (2 pi) = 683565275.6 binary-angle units.
  EXPECT_EQ(UradToAngle(1000000).raw(), 683565276U);
  EXPECT_EQ(UradToAngle(-1000000).raw(), 0U - 683565276U);
  // 1 rad/s in Q16 = 65536; 1 urad/s = 0.0655 Q16 units.
  EXPECT_EQ(Q16ToMicro(fw::Q16::FromRaw(65536)), 1000000);
  EXPECT_EQ(Q16ToMicro(fw::Q16::FromRaw(-98304)), -1500000);
  EXPECT_EQ(MicroToQ16(10470000).raw(), 686162);  // 10.47 * 65536 = 686161.9
  EXPECT_EQ(MicroToQ16(-7).raw(), 0);
}

TEST(Units, VelocityModeCommandAndSafeOutput) {
  fw::ServoCommand c;
  c.enabled = true;
  c.velocity_rad_s = fw::Q16::FromRaw(-131072);  // -2 rad/s
  c.target = fw::BinaryAngle::FromRaw(0x40000000U);
  can::MitCommand m = ToMitCommand(c, 20000);
  EXPECT_EQ(m.velocity_urad_s, -2000000);
  EXPECT_EQ(m.position_urad, 1570796);
  EXPECT_EQ(m.kp_unm_per_rad, 0);
  EXPECT_EQ(m.kd_unm_s_per_rad, 20000);
  EXPECT_EQ(m.torque_unm, 0);
  c.enabled = false;
  m = ToMitCommand(c, 20000);
  EXPECT_EQ(m.velocity_urad_s, 0);
  EXPECT_EQ(m.kp_unm_per_rad, 0);
}

TEST(Units, ReplyToFeedback) {
  const fw::ServoFeedback f = FromMitReply(can::MitReply{1, -1000000, 500000, 0}, 1234);
  EXPECT_EQ(f.angle.raw(), 0U - 683565276U);
  EXPECT_EQ(f.velocity_rad_s.raw(), 32768);
  EXPECT_EQ(f.timestamp_us, 1234U);
}

TEST(Watchdog, TripsOnlyAfterTheTimeout) {
  Watchdog w(10);
  EXPECT_FALSE(w.Expired(1000));  // not started
  Watchdog wrap(10);
  wrap.Start(0xFFFFFFFAU);  // times wrap at 2^32 us: differences still count
  EXPECT_FALSE(wrap.Expired(4));
  EXPECT_TRUE(wrap.Expired(5));
  w.Start(100);
  EXPECT_FALSE(w.Expired(110));
  EXPECT_TRUE(w.Expired(111));
  w.Feed(111);
  EXPECT_FALSE(w.Expired(121));
  EXPECT_TRUE(w.Expired(122));
}
// Frames the test queues come in; frames the board sends are kept. Waiting for a frame that
// is not there advances the clock by the wait, as a blocking receive would.
class MemoryPort final : public FramePort {
 public:
  bool Send(const can::Frame& f) override {
    if (refuse_sends) return false;
    sent.push_back(f);
    return true;
  }
  bool Receive(can::Frame* f, uint32_t wait_us) override {
    if (rx.empty()) {
      now_us += wait_us;
      return false;
    }
    *f = rx.front();
    rx.pop_front();
    return true;
  }
  uint32_t NowUs() override { return now_us; }
  void Flush() override { ++flushes; }

  std::deque<can::Frame> rx;
  std::vector<can::Frame> sent;
  uint32_t now_us = 0;
  int flushes = 0;
  bool refuse_sends = false;
};

void QueueImu(MemoryPort& port, uint16_t seq, int16_t gyro_x, int16_t accel_z) {
  can::ImuVector g{seq, {gyro_x, 0, 0}};
  can::ImuVector a{seq, {0, 0, accel_z}};
  port.rx.push_back(can::EncodeImuGyro(g));
  port.rx.push_back(can::EncodeImuAccel(a));
}

void QueueReplies(MemoryPort& port, const CanBoardConfig& cfg) {
  for (const can::MotorConfig& m : cfg.motors) {
    port.rx.push_back(can::EncodeMitReply(m, can::MitReply{m.node_id, 100000, 0, 0}, nullptr));
  }
}

// The MIT commands among the sent frames, decoded (servo index, velocity urad/s).
std::vector<can::MitCommand> SentCommands(const MemoryPort& port, const CanBoardConfig& cfg,
                                          std::vector<int>* servo = nullptr) {
  std::vector<can::MitCommand> out;
  for (const can::Frame& f : port.sent) {
    for (int i = 0; i < fw::kNumServos; ++i) {
      if (f.id != cfg.motors[i].node_id) continue;
      can::MitCommand c;
      if (can::DecodeMitCommand(cfg.motors[i], f, &c, nullptr) == can::Status::kOk) {
        out.push_back(c);
        if (servo != nullptr) servo->push_back(i);
      }
    }
  }
  return out;
}

TEST(CanBoard, PairsImuFramesBySequenceAndCountsGaps) {
  MemoryPort port;
  CanBoard board;
  board.Open(&port, CanBoardConfig{});
  QueueImu(port, 5, 123, -2048);
  port.rx.push_back(can::EncodeImuAccel(can::ImuVector{6, {1, 2, 3}}));  // no gyro half
  ASSERT_EQ(board.BeginTick(0), TickStart::kReady);
  fw::ImuSample s;
  ASSERT_TRUE(board.PollImu(&s));
  EXPECT_EQ(s.gyro_raw[0], 123);
  EXPECT_EQ(s.accel_raw[2], -2048);
  EXPECT_FALSE(board.PollImu(&s));  // consumed; the unpaired accel frame made no sample
  QueueImu(port, 8, 1, 1);          // samples 6 and 7 lost
  board.BeginTick(0);
  EXPECT_TRUE(board.PollImu(&s));
  EXPECT_EQ(board.stats().imu_samples, 2U);
  EXPECT_EQ(board.stats().imu_seq_gaps, 2U);
}

TEST(CanBoard, SilentServosTripTheWatchdogAndOnlySafeCommandsFollow) {
  MemoryPort port;
  CanBoardConfig cfg;
  CanBoard board;
  board.Open(&port, cfg);
  fw::ServoCommand moving;
  moving.enabled = true;
  moving.velocity_rad_s = fw::Q16::FromInt(3);
  // Alive: replies every tick, commands pass through.
  for (uint32_t t = 0; t < 50; ++t) {
    port.now_us = t * 1000;
    QueueImu(port, static_cast<uint16_t>(t), 0, 0);
    QueueReplies(port, cfg);
    board.BeginTick(0);
    board.SendServo(0, moving);
    board.SendServo(1, moving);
  }
  EXPECT_EQ(board.fault_flags() & can::kFaultServo1Stale, 0);
  EXPECT_EQ(board.stats().servo_commands, 100U);
  // Silent servos (IMU alive): the fault comes after servo_timeout_us, not before.
  const uint32_t last_reply_us = 49 * 1000;
  uint32_t fault_us = 0;
  size_t commands_before_fault = 0;
  for (uint32_t t = 50; t < 200; ++t) {
    port.now_us = t * 1000;
    QueueImu(port, static_cast<uint16_t>(t), 0, 0);
    const size_t before = SentCommands(port, cfg).size();
    board.BeginTick(0);
    if (fault_us == 0 && (board.fault_flags() & can::kFaultServo1Stale) != 0) {
      commands_before_fault = before;
    }
    board.SendServo(0, moving);
    board.SendServo(1, moving);
    if (fault_us == 0 && (board.fault_flags() & can::kFaultServo1Stale) != 0) fault_us = t * 1000;
  }
  EXPECT_EQ(board.fault_flags() & (can::kFaultServo1Stale | can::kFaultServo2Stale),
            can::kFaultServo1Stale | can::kFaultServo2Stale);
  EXPECT_EQ(board.fault_flags() & can::kFaultImuStale, 0);
  EXPECT_GT(fault_us - last_reply_us, cfg.servo_timeout_us);
  EXPECT_LE(fault_us - last_reply_us, cfg.servo_timeout_us + 1000);
  EXPECT_EQ(board.stats().first_fault_us, fault_us);
  EXPECT_EQ(board.stats().last_reply_us[0], last_reply_us);
  // After the fault: only safe commands (velocity 0), both servos at once, then every 20 ms.
  std::vector<int> servo;
  const std::vector<can::MitCommand> all = SentCommands(port, cfg, &servo);
  ASSERT_GT(commands_before_fault, 0U);
  const std::vector<can::MitCommand> after(all.begin() + static_cast<long>(commands_before_fault),
                                           all.end());
  const uint32_t faulted_ms = (200 * 1000 - fault_us) / 1000;
  EXPECT_EQ(after.size(), 2 * (faulted_ms / 20 + 1));
  EXPECT_EQ(board.stats().safe_commands, after.size());
  // The safe command as it crosses the bus: v_des = 0 is the 12-bit code nearest to zero.
  can::MitCommand safe;
  ASSERT_EQ(can::DecodeMitCommand(
                cfg.motors[0],
                can::EncodeMitCommand(
                    cfg.motors[0], ToMitCommand(fw::ServoCommand{}, cfg.kd_velocity_unm_s_per_rad),
                    nullptr),
                &safe, nullptr),
            can::Status::kOk);
  EXPECT_LT(std::abs(safe.velocity_urad_s), 4000);  // half of 32 rad/s / 4095
  for (size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].velocity_urad_s, safe.velocity_urad_s);
    EXPECT_EQ(after[i].kd_unm_s_per_rad, all[0].kd_unm_s_per_rad);         // the same damping
    EXPECT_EQ(servo[commands_before_fault + i], static_cast<int>(i % 2));  // pairs: 0 then 1
  }
}

TEST(CanBoard, LockstepTicksOnSyncAndAnswersDone) {
  MemoryPort port;
  CanBoardConfig cfg;
  cfg.lockstep = true;
  CanBoard board;
  board.Open(&port, cfg);
  QueueImu(port, 7, 1, 2);
  port.rx.push_back(can::Encode(can::LockstepSync{7, 2}));
  ASSERT_EQ(board.BeginTick(100), TickStart::kReady);
  EXPECT_EQ(board.step(), 7U);
  EXPECT_EQ(board.NowUs(), 7000U);  // plant time, not the port's clock
  fw::ServoCommand c;
  board.SendServo(0, c);
  board.EndTick();
  ASSERT_EQ(port.sent.size(), 2U);
  can::LockstepDone done;
  ASSERT_EQ(can::Decode(port.sent.back(), &done), can::Status::kOk);
  EXPECT_EQ(done.step, 7U);
  EXPECT_EQ(done.data_frames, 1);  // the one command of this tick
  EXPECT_EQ(board.stats().lockstep_missing, 0U);
  EXPECT_EQ(port.flushes, 1);
  // A SYNC that announces more data frames than arrived is counted.
  QueueImu(port, 8, 1, 2);
  port.rx.push_back(can::Encode(can::LockstepSync{8, 3}));
  ASSERT_EQ(board.BeginTick(100), TickStart::kReady);
  EXPECT_EQ(board.stats().lockstep_missing, 1U);
  // No SYNC within the timeout: kTimeout after the port's clock moved on.
  const uint32_t before_us = port.now_us;
  EXPECT_EQ(board.BeginTick(100), TickStart::kTimeout);
  EXPECT_GE(port.now_us - before_us, 100'000U);
  // CONTROL end.
  can::LockstepControl end;
  end.op = can::LockstepOp::kEnd;
  port.rx.push_back(can::Encode(end));
  EXPECT_EQ(board.BeginTick(100), TickStart::kEnd);
}

TEST(CanBoard, BadFramesRaiseTheDecodeFaultInTelemetry) {
  MemoryPort port;
  CanBoard board;
  board.Open(&port, CanBoardConfig{});
  can::Frame bad = can::EncodeImuGyro(can::ImuVector{1, {0, 0, 0}});
  bad.dlc = 5;  // the DBC says 8
  port.rx.push_back(bad);
  board.BeginTick(0);
  EXPECT_EQ(board.decoder().counters().wrong_dlc, 1U);
  EXPECT_NE(board.fault_flags() & can::kFaultDecodeErrors, 0);
  fw::Telemetry t;
  t.tick = 10;
  board.Publish(t);
  ASSERT_EQ(port.sent.size(), 3U);  // status, attitude, servo
  can::TelemetryStatus st;
  ASSERT_EQ(can::Decode(port.sent[0], &st), can::Status::kOk);
  EXPECT_NE(st.fault_flags & can::kFaultDecodeErrors, 0);
  t.tick = 11;  // decimated: nothing
  board.Publish(t);
  EXPECT_EQ(port.sent.size(), 3U);
}

// A board whose IMU is wired to the MCU: samples come from the device, the bus's IMU frames
// are ignored, and the device feeds the IMU watchdog.
class CountingImu final : public ImuDevice {
 public:
  bool Poll(fw::ImuSample* out) override {
    if (!ready) return false;
    out->gyro_raw[1] = 77;
    ready = false;
    return true;
  }
  bool ready = false;
};

TEST(CanBoard, AWiredImuReplacesTheBusImu) {
  MemoryPort port;
  CountingImu imu;
  CanBoard board;
  board.Open(&port, CanBoardConfig{});
  board.SetImuDevice(&imu);
  QueueImu(port, 1, 5, 5);
  board.BeginTick(0);
  fw::ImuSample s;
  EXPECT_FALSE(board.PollImu(&s));  // the bus sample is not the IMU's
  for (uint32_t t = 1; t <= 30; ++t) {
    port.now_us = t * 1000;
    imu.ready = true;
    board.BeginTick(0);
    ASSERT_TRUE(board.PollImu(&s));
    EXPECT_EQ(s.gyro_raw[1], 77);
  }
  EXPECT_EQ(board.fault_flags() & can::kFaultImuStale, 0);
  port.now_us += CanBoardConfig{}.imu_timeout_us + 1000;  // the device goes quiet
  board.BeginTick(0);
  EXPECT_NE(board.fault_flags() & can::kFaultImuStale, 0);
}

TEST(CanBoard, RefusedFramesAreCounted) {
  MemoryPort port;
  port.refuse_sends = true;
  CanBoard board;
  board.Open(&port, CanBoardConfig{});
  fw::ServoCommand c;
  board.SendServo(0, c);
  board.SendHello(1);
  EXPECT_EQ(board.stats().send_failed, 2U);
  EXPECT_EQ(board.stats().servo_commands, 0U);
}

}  // namespace
}  // namespace felis::hal::canbus
