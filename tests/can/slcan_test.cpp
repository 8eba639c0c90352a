// SPDX-License-Identifier: MIT
// The slcan line codec (hal/canbus/slcan.hpp) shared by the Cortex-M processor-in-the-loop port
// and `felis pil`: hand-written lines, every felis frame kind round trip, and malformed input
// counted and dropped with the decoder back in step at the next line.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "felis/can/ids.hpp"
#include "felis/can/messages.hpp"
#include "felis/can/mit.hpp"
#include "felis/hal/canbus/slcan.hpp"

namespace felis::hal::canbus::slcan {
namespace {

std::string Line(const can::Frame& f) {
  char buf[kMaxLineBytes];
  const size_t n = EncodeLine(f, buf, sizeof buf);
  return std::string(buf, n);
}

// Feeds a string; returns the frames it completed.
std::vector<can::Frame> Feed(LineDecoder& d, const std::string& bytes) {
  std::vector<can::Frame> out;
  can::Frame f;
  for (char c : bytes) {
    if (d.Push(static_cast<uint8_t>(c), &f)) out.push_back(f);
  }
  return out;
}

bool Same(const can::Frame& a, const can::Frame& b) {
  return a.id == b.id && a.dlc == b.dlc && std::memcmp(a.data, b.data, a.dlc) == 0;
}

TEST(Slcan, EncodesLawicelLines) {
  can::Frame f;
  f.id = 0x021;
  f.dlc = 8;
  const uint8_t data[8] = {0xE8, 0x03, 0x00, 0x00, 0x0A, 0xBC, 0xFF, 0x7F};
  std::memcpy(f.data, data, 8);
  EXPECT_EQ(Line(f), "t0218E80300000ABCFF7F\r");
  EXPECT_EQ(Line(f).size(), kMaxLineBytes);
  f.id = 0x7F2;
  f.dlc = 0;
  EXPECT_EQ(Line(f), "t7F20\r");
}

TEST(Slcan, RefusesWhatNoLineCarries) {
  char buf[kMaxLineBytes];
  can::Frame f;
  f.id = 0x800;  // beyond 11 bits
  EXPECT_EQ(EncodeLine(f, buf, sizeof buf), 0U);
  f.id = 0x100;
  f.dlc = 9;
  EXPECT_EQ(EncodeLine(f, buf, sizeof buf), 0U);
  f.dlc = 8;
  EXPECT_EQ(EncodeLine(f, buf, kMaxLineBytes - 1), 0U);  // one byte short
  EXPECT_EQ(EncodeLine(f, nullptr, 64), 0U);
}

TEST(Slcan, EveryFelisFrameRoundTrips) {
  const can::MotorConfig m1 = can::DefaultServoConfig(1);
  std::vector<can::Frame> frames = {
      can::EncodeImuGyro({7, {-32767, 0, 32767}}),
      can::EncodeImuAccel({7, {1, -2, 2048}}),
      can::EncodeMitReply(m1, can::MitReply{1, -1000000, 500000, 0}, nullptr),
      can::EncodeMitCommand(m1, can::MitCommand{1570796, -2000000, 0, 20000, 0}, nullptr),
      can::Encode(can::LockstepSync{123456, 4}),
      can::Encode(can::LockstepDone{123456, 2, can::WirePhase::kFalling}),
      can::Encode(can::LockstepControl{can::LockstepOp::kEnd}),
  };
  LineDecoder d;
  std::string stream;
  for (const can::Frame& f : frames) stream += Line(f);
  const std::vector<can::Frame> got = Feed(d, stream);
  ASSERT_EQ(got.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(Same(got[i], frames[i])) << i;
  EXPECT_EQ(d.counters().frames, frames.size());
  EXPECT_EQ(d.counters().Dropped(), 0U);
}

TEST(Slcan, AcceptsLowercaseAndLineFeeds) {
  LineDecoder d;
  const std::vector<can::Frame> got = Feed(d, "t0012abCD\r\n");
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x001U);
  EXPECT_EQ(got[0].dlc, 2U);
  EXPECT_EQ(got[0].data[0], 0xAB);
  EXPECT_EQ(got[0].data[1], 0xCD);
  EXPECT_EQ(d.counters().ignored, 1U);  // the empty line after the CR
}

TEST(Slcan, IgnoresSetupCommandsAcksAndOtherFrameKinds) {
  LineDecoder d;
  // What slcand sends a device (close, bit rate, open), an ACK, a NACK, an extended and a
  // remote frame: none is a frame for the controller, none is an error.
  const std::vector<can::Frame> got =
      Feed(d, "C\rS8\rO\r\r\x07T1234567821122\rr1230\rR123456780\rt1001AA\r");
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x100U);
  EXPECT_EQ(d.counters().ignored, 8U);
  EXPECT_EQ(d.counters().Dropped(), 0U);
}

TEST(Slcan, MalformedLinesAreCountedAndDropped) {
  struct Case {
    const char* line;
    const char* why;
  };
  const Case cases[] = {
      {"t00", "too short for a header"},
      {"t001", "no DLC"},
      {"t0019", "DLC 9"},
      {"t001X", "DLC not a digit"},
      {"t0012AB", "fewer data digits than the DLC"},
      {"t0011ABCD", "more data digits than the DLC"},
      {"t8001AA", "ID above 0x7FF"},
      {"tG011AA", "ID digit not hex"},
      {"t0011AZ", "data digit not hex"},
  };
  for (const Case& c : cases) {
    LineDecoder d;
    // The bad line, then a good one: the decoder must be back in step.
    const std::vector<can::Frame> got = Feed(d, std::string(c.line) + "\rt0200\r");
    EXPECT_EQ(d.counters().malformed, 1U) << c.why;
    ASSERT_EQ(got.size(), 1U) << c.why;
    EXPECT_EQ(got[0].id, 0x020U) << c.why;
    EXPECT_EQ(got[0].dlc, 0U) << c.why;
  }
}

TEST(Slcan, OverlongLinesAreDroppedUpToTheirEnd) {
  LineDecoder d;
  // 200 hex digits without a CR, as a stream that lost its line ends would send; it must not
  // overrun the line buffer, and must cost nothing after its end.
  const std::string junk = "t001" + std::string(200, 'A');
  const std::vector<can::Frame> got = Feed(d, junk + "\rt0211FF\r");
  EXPECT_EQ(d.counters().overlong, 1U);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x021U);
  EXPECT_EQ(got[0].data[0], 0xFF);
}

TEST(Slcan, ResetForgetsAPartialLine) {
  LineDecoder d;
  can::Frame f;
  for (char c : std::string("t0218E803")) d.Push(static_cast<uint8_t>(c), &f);
  d.Reset();
  const std::vector<can::Frame> got = Feed(d, "t1000\r");
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x100U);
  EXPECT_EQ(d.counters().Dropped(), 0U);
}

TEST(Slcan, EveryByteValueIsSafe) {
  // All 256 byte values, twice, between line ends: counted somewhere, never a crash, and any
  // frame that comes out is a valid classic standard frame.
  LineDecoder d;
  std::string stream;
  for (int rep = 0; rep < 2; ++rep) {
    for (int b = 0; b < 256; ++b) stream.push_back(static_cast<char>(b));
  }
  stream += "\r";
  for (const can::Frame& f : Feed(d, stream)) {
    EXPECT_LE(f.id, can::kMaxStandardId);
    EXPECT_LE(f.dlc, can::kMaxDlc);
  }
  const LineCounters& c = d.counters();
  // Line ends in the stream: CR, LF and BEL twice each, plus the final CR.
  EXPECT_EQ(c.frames + c.malformed + c.overlong + c.ignored, 7U);
}

}  // namespace
}  // namespace felis::hal::canbus::slcan
