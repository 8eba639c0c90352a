// SPDX-License-Identifier: MIT
// The parts of hal/socketcan that need no kernel CAN: candump -L formatting, fw <-> MIT unit
// conversions, the watchdog, and a socket on a missing interface failing cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "felis/can/decoder.hpp"
#include "felis/can/messages.hpp"
#include "felis/can/mit.hpp"
#include "felis/hal/socketcan/bus_model.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/hal/socketcan/candump_log.hpp"
#include "felis/hal/socketcan/units.hpp"
#include "felis/hal/socketcan/watchdog.hpp"

namespace felis::hal::socketcan {
namespace {

std::string Line(int64_t ts_ns, const can::Frame& f, bool err = false) {
  char buf[96];
  const size_t n = FormatCandumpLine(ts_ns, "vcan0", f, err, buf, sizeof buf);
  return std::string(buf, n);
}

TEST(Candump, StandardFrameLine) {
  can::Frame f;
  f.id = 0x1;
  f.dlc = 8;
  const uint8_t d[8] = {0x80, 0x00, 0x80, 0x00, 0x00, 0x00, 0x08, 0x0A};
  for (int i = 0; i < 8; ++i) {
    f.data[i] = d[i];
  }
  EXPECT_EQ(Line(1700000000123456789LL, f), "(1700000000.123456) vcan0 001#800080000000080A\n");
}

TEST(Candump, EmptyErrorAndExtendedFrames) {
  can::Frame f;
  f.id = 0x7F0;
  f.dlc = 0;
  EXPECT_EQ(Line(5000, f), "(0.000005) vcan0 7F0#\n");
  can::Frame e;
  e.id = 0x40;  // CAN_ERR_BUSOFF
  e.dlc = 8;
  EXPECT_EQ(Line(1000000000, e, true), "(1.000000) vcan0 20000040#0000000000000000\n");
  can::Frame x;
  x.id = 0x12345;
  x.dlc = 1;
  x.data[0] = 0xAB;
  EXPECT_EQ(Line(0, x), "(0.000000) vcan0 00012345#AB\n");
  char tiny[8];
  EXPECT_EQ(FormatCandumpLine(0, "vcan0", f, false, tiny, sizeof tiny), 0U);
}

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
  w.Start(100);
  EXPECT_FALSE(w.Expired(110));
  EXPECT_TRUE(w.Expired(111));
  w.Feed(111);
  EXPECT_FALSE(w.Expired(121));
  EXPECT_TRUE(w.Expired(122));
}

TEST(CanSocket, MissingInterfaceFailsCleanly) {
  CanSocket s;
  EXPECT_FALSE(s.Open("felisnone0", {}));
  EXPECT_FALSE(s.error().empty());
  EXPECT_EQ(s.Send(can::Encode(can::TelemetryBus{})), SendResult::kDown);
  can::Frame f;
  int64_t ts = 0;
  EXPECT_EQ(s.Receive(&f, &ts, 0), RecvResult::kDown);
  EXPECT_EQ(s.stats().tx_frames, 0U);
}

}  // namespace
}  // namespace felis::hal::socketcan

namespace felis::hal::socketcan {
namespace {

// The in-process helpers must give exactly what the SocketCanBoard derives from the frames.
TEST(BusModel, FeedbackViaBusEqualsTheBoardsDecodeOfThePlantsFrame) {
  const can::MotorConfig m = can::DefaultServoConfig(2);
  for (double a = -1.9; a < 1.9; a += 0.0137) {
    const double v = a * 5.1;
    const can::Frame f = can::EncodeMitReply(m, ReplyFromPlant(m, a, v, 0.01), nullptr);
    can::Decoder dec(&m, 1);
    can::Message msg;
    ASSERT_EQ(dec.Decode(f, &msg), can::Status::kOk);
    const fw::ServoFeedback board = FromMitReply(msg.mit_reply, 77);
    const fw::ServoFeedback local = FeedbackViaBus(m, a, v, 0.01, 77);
    ASSERT_EQ(board.angle.raw(), local.angle.raw()) << a;
    ASSERT_EQ(board.velocity_rad_s.raw(), local.velocity_rad_s.raw()) << a;
    // And the bus costs at most half a 16-bit step (61 urad) plus the conversions' rounding.
    EXPECT_NEAR(static_cast<double>(local.angle.Signed()) * 2 * M_PI / 4294967296.0, a, 62e-6);
  }
}

TEST(BusModel, CommandViaBusIsWhatThePlantDecodes) {
  const can::MotorConfig m = can::DefaultServoConfig(1);
  fw::ServoCommand c;
  c.enabled = true;
  c.velocity_rad_s = fw::Q16::FromRaw(-300000);  // -4.5776 rad/s
  const can::Frame f = can::EncodeMitCommand(m, ToMitCommand(c, 20000), nullptr);
  can::MitCommand d;
  ASSERT_EQ(can::DecodeMitCommand(m, f, &d, nullptr), can::Status::kOk);
  EXPECT_EQ(CommandViaBus(m, c, 20000), VelocityFromCommand(d));
  EXPECT_NEAR(CommandViaBus(m, c, 20000), -300000 / 65536.0, 32.0 / 4095 / 2 + 1e-6);
  c.enabled = false;
  EXPECT_NEAR(CommandViaBus(m, c, 20000), 0.0, 32.0 / 4095 / 2 + 1e-6);
}

}  // namespace
}  // namespace felis::hal::socketcan

// The socket paths that need no kernel CAN, through a socketpair standing in for CAN_RAW.
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

namespace felis::hal::socketcan {
namespace {

class SocketPairTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(socketpair(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0, fds_), 0);
    sock_.Adopt(fds_[0], "felisnone0");
  }
  void TearDown() override { close(fds_[1]); }
  int fds_[2] = {-1, -1};
  CanSocket sock_;
};

TEST_F(SocketPairTest, FullQueueIsRetriedWithinTheBudgetThenDroppedAndCounted) {
  const can::Frame f = can::Encode(can::TelemetryBus{1, 2, 3, 4});
  int sent = 0;
  while (sock_.Send(f, 0) == SendResult::kOk) {
    ++sent;  // fill the peer's receive queue
  }
  ASSERT_GT(sent, 0);
  EXPECT_EQ(sock_.stats().tx_dropped, 1U);
  const int64_t t0 = MonotonicNs();
  EXPECT_EQ(sock_.Send(f, 3000), SendResult::kDropped);
  const int64_t waited_us = (MonotonicNs() - t0) / 1000;
  EXPECT_GE(waited_us, 3000);
  EXPECT_LT(waited_us, 200000);  // bounded: never blocks the 1 kHz loop for long
  EXPECT_EQ(sock_.stats().tx_dropped, 2U);
  EXPECT_GT(sock_.stats().enobufs_retries, 0U);
  can_frame cf{};
  ASSERT_EQ(read(fds_[1], &cf, sizeof cf), static_cast<ssize_t>(sizeof cf));  // room for one
  EXPECT_EQ(sock_.Send(f, 3000), SendResult::kOk);
  EXPECT_EQ(sock_.stats().tx_frames, static_cast<uint64_t>(sent) + 1);
}

TEST_F(SocketPairTest, ReceivesDataAndErrorFrames) {
  can_frame cf{};
  cf.can_id = 0x021;
  cf.can_dlc = 8;
  cf.data[3] = 0x7F;
  ASSERT_EQ(write(fds_[1], &cf, sizeof cf), static_cast<ssize_t>(sizeof cf));
  can::Frame f;
  int64_t ts = 0;
  uint32_t err = 0;
  ASSERT_EQ(sock_.Receive(&f, &ts, 100, &err), RecvResult::kFrame);
  EXPECT_EQ(f.id, 0x021U);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[3], 0x7F);
  EXPECT_GT(ts, 0);
  cf.can_id = CAN_ERR_FLAG | 0x004U;  // CAN_ERR_CRTL: controller problems
  ASSERT_EQ(write(fds_[1], &cf, sizeof cf), static_cast<ssize_t>(sizeof cf));
  ASSERT_EQ(sock_.Receive(&f, &ts, 100, &err), RecvResult::kErrorFrame);
  EXPECT_EQ(err, 0x004U);
  EXPECT_FALSE(sock_.is_down());
  cf.can_id = CAN_ERR_FLAG | 0x040U;  // CAN_ERR_BUSOFF: the interface is down for us
  ASSERT_EQ(write(fds_[1], &cf, sizeof cf), static_cast<ssize_t>(sizeof cf));
  ASSERT_EQ(sock_.Receive(&f, &ts, 100, &err), RecvResult::kErrorFrame);
  EXPECT_TRUE(sock_.is_down());
  EXPECT_EQ(sock_.stats().rx_error_frames, 2U);
  EXPECT_EQ(sock_.stats().down_events, 1U);
  EXPECT_EQ(sock_.Receive(&f, &ts, 0, &err), RecvResult::kDown);
  usleep(25000);  // past the 20 ms recovery interval: Recover() runs and fails (no such iface)
  EXPECT_EQ(sock_.Receive(&f, &ts, 0, &err), RecvResult::kDown);
  EXPECT_EQ(sock_.stats().recoveries, 0U);
}

}  // namespace
}  // namespace felis::hal::socketcan
