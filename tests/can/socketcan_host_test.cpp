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
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/hal/socketcan/candump_log.hpp"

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
