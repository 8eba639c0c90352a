// SPDX-License-Identifier: MIT
// MIT Mini Cheetah codec against frames computed by hand (see each test's comment for the
// arithmetic) with the default waist-servo ranges: p +-4 rad, v +-16 rad/s, kp 0..10, kd 0..0.5,
// t +-0.5 N m.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "felis/can/mit.hpp"
#include "frame_bytes.hpp"

namespace felis::can {
namespace {


const MotorConfig kServo1 = DefaultServoConfig(1);
const MotorConfig kServo2 = DefaultServoConfig(2);

TEST(MitCommand, AllRangeMinimaEncodeToZeros) {
  MitCommand c{-4000000, -16000000, 0, 0, -500000};
  bool sat = false;
  const Frame f = EncodeMitCommand(kServo1, c, &sat);
  EXPECT_FALSE(sat);
  EXPECT_EQ(f.id, 1U);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(DataOf(f), (Bytes{0, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(MitCommand, AllRangeMaximaEncodeToOnesAndAreNotSpecial) {
  MitCommand c{4000000, 16000000, 10000000, 500000, 500000};
  const Frame f = EncodeMitCommand(kServo1, c, nullptr);
  EXPECT_EQ(DataOf(f), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  MitCommand d;
  MitSpecial s = MitSpecial::kSetZero;
  ASSERT_EQ(DecodeMitCommand(kServo1, f, &d, &s), Status::kOk);
  EXPECT_EQ(s, MitSpecial::kNone);
  EXPECT_EQ(d.position_urad, 4000000);
  EXPECT_EQ(d.velocity_urad_s, 16000000);
  EXPECT_EQ(d.kp_unm_per_rad, 10000000);
  EXPECT_EQ(d.kd_unm_s_per_rad, 500000);
  EXPECT_EQ(d.torque_unm, 500000);
}

// Zero position: 4/8 * 65535 = 32767.5 -> 32768 = 0x8000 (round half up; the reference's
// truncation would give 0x7FFF). Zero velocity: 16/32 * 4095 = 2047.5 -> 0x800. Zero torque:
// 0x800. kp = kd = 0 -> 0. Bytes: 80 00 | 80 0|0 00 | 00 0|8 00.
TEST(MitCommand, MidRangeZeroCommand) {
  const Frame f = EncodeMitCommand(kServo2, MitCommand{}, nullptr);
  EXPECT_EQ(f.id, 2U);
  EXPECT_EQ(DataOf(f), (Bytes{0x80, 0x00, 0x80, 0x00, 0x00, 0x00, 0x08, 0x00}));
}

// p = 1 rad: 5/8 * 65535 = 40959.375 -> 40959 = 0x9FFF. v = 2 rad/s: 18/32 * 4095 = 2303.44
// -> 0x8FF. kp = 5: 2047.5 -> 0x800. kd = 0.1: 0.2 * 4095 = 819 = 0x333. t = -0.25 N m:
// 0.25 * 4095 = 1023.75 -> 0x400. Bytes: 9F FF | 8F | F|8 | 00 | 33 | 3|4 | 00.
TEST(MitCommand, HandComputedMixedCommand) {
  MitCommand c{1000000, 2000000, 5000000, 100000, -250000};
  const Frame f = EncodeMitCommand(kServo1, c, nullptr);
  EXPECT_EQ(DataOf(f), (Bytes{0x9F, 0xFF, 0x8F, 0xF8, 0x00, 0x33, 0x34, 0x00}));
  MitCommand d;
  ASSERT_EQ(DecodeMitCommand(kServo1, f, &d, nullptr), Status::kOk);
  // Decoded = min + round(raw * span / full): 40959 * 8e6 / 65535 = 4999954.2 -> 999954 urad.
  EXPECT_EQ(d.position_urad, 999954);
  // 2303 * 32e6 / 4095 = 17996581.2 -> 1996581 urad/s.
  EXPECT_EQ(d.velocity_urad_s, 1996581);
  // 2048 * 10e6 / 4095 = 5001221.0 -> 5001221.
  EXPECT_EQ(d.kp_unm_per_rad, 5001221);
  EXPECT_EQ(d.kd_unm_s_per_rad, 100000);
  // 1024 * 1e6 / 4095 = 250061.05 -> -500000 + 250061 = -249939.
  EXPECT_EQ(d.torque_unm, -249939);
}

TEST(MitCommand, OutOfRangeValuesSaturateAndAreFlagged) {
  MitCommand c{9000000, -20000000, -1, 600000, 0};
  bool sat = false;
  const Frame f = EncodeMitCommand(kServo1, c, &sat);
  EXPECT_TRUE(sat);
  EXPECT_EQ(DataOf(f), (Bytes{0xFF, 0xFF, 0x00, 0x00, 0x00, 0xFF, 0xF8, 0x00}));
}

TEST(MitSpecial, FramesMatchTheProtocolBytes) {
  const Bytes prefix7 = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00};
  struct Case {
    MitSpecial special;
    uint8_t last;
  };
  for (const Case& k : {Case{MitSpecial::kEnterMotorMode, 0xFC},
                        Case{MitSpecial::kExitMotorMode, 0xFD}, Case{MitSpecial::kSetZero, 0xFE}}) {
    const Frame f = EncodeMitSpecial(kServo2, k.special);
    Bytes want = prefix7;
    want[7] = k.last;
    EXPECT_EQ(f.id, 2U);
    EXPECT_EQ(f.dlc, 8);
    EXPECT_EQ(DataOf(f), want);
    MitSpecial got = MitSpecial::kNone;
    MitCommand untouched{1, 2, 3, 4, 5};
    ASSERT_EQ(DecodeMitCommand(kServo2, f, &untouched, &got), Status::kOk);
    EXPECT_EQ(got, k.special);
    EXPECT_EQ(untouched.position_urad, 1);  // special frames carry no command values
  }
}

TEST(MitSpecial, SevenFfBytesWithAnotherLastByteIsAnOrdinaryCommand) {
  const Frame f = FrameOf(1, 8, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB});
  MitCommand d;
  MitSpecial s = MitSpecial::kSetZero;
  ASSERT_EQ(DecodeMitCommand(kServo1, f, &d, &s), Status::kOk);
  EXPECT_EQ(s, MitSpecial::kNone);
  EXPECT_EQ(d.position_urad, 4000000);
  // torque raw 0xFFB = 4091: -500000 + round(4091 * 1e6 / 4095) = -500000 + 999023 = 499023.
  EXPECT_EQ(d.torque_unm, 499023);
}

TEST(MitCommand, RejectsEveryWrongDlcAndForeignId) {
  for (uint8_t dlc = 0; dlc <= 8; ++dlc) {
    if (dlc == 8) {
      continue;
    }
    EXPECT_EQ(DecodeMitCommand(kServo1, FrameOf(1, dlc, {}), nullptr, nullptr), Status::kWrongDlc)
        << dlc;
  }
  EXPECT_EQ(DecodeMitCommand(kServo1, FrameOf(2, 8, {}), nullptr, nullptr), Status::kUnknownId);
  EXPECT_EQ(DecodeMitCommand(kServo1, FrameOf(0x101, 8, {}), nullptr, nullptr), Status::kUnknownId);
}

// Reply from node 2: p = 0 -> 0x8000, v = -16 rad/s -> 0x000, t = +0.5 N m -> 0xFFF.
// Bytes: 02 | 80 00 | 00 | 0|F | FF.
TEST(MitReply, HandComputedReply) {
  MitReply r{2, 0, -16000000, 500000};
  const Frame f = EncodeMitReply(kServo2, r, nullptr);
  EXPECT_EQ(f.id, kMitMasterId);
  EXPECT_EQ(f.dlc, 6);
  EXPECT_EQ(DataOf(f), (Bytes{0x02, 0x80, 0x00, 0x00, 0x0F, 0xFF, 0x00, 0x00}));
  const MotorConfig motors[2] = {kServo1, kServo2};
  MitReply d;
  uint32_t index = 9;
  ASSERT_EQ(DecodeMitReply(motors, 2, f, &d, &index), Status::kOk);
  EXPECT_EQ(index, 1U);
  EXPECT_EQ(d.node_id, 2);
  // 32768 * 8e6 / 65535 = 4000061.0 -> 61 urad: the 16-bit grid has no exact zero.
  EXPECT_EQ(d.position_urad, 61);
  EXPECT_EQ(d.velocity_urad_s, -16000000);
  EXPECT_EQ(d.torque_unm, 500000);
}

TEST(MitReply, RejectsUnknownNodeWrongDlcAndWrongId) {
  const MotorConfig motors[2] = {kServo1, kServo2};
  Frame f = EncodeMitReply(kServo1, MitReply{}, nullptr);
  f.data[0] = 3;
  EXPECT_EQ(DecodeMitReply(motors, 2, f, nullptr, nullptr), Status::kUnknownId);
  f.data[0] = 1;
  EXPECT_EQ(DecodeMitReply(motors, 2, f, nullptr, nullptr), Status::kOk);
  for (int dlc : {0, 1, 5, 7, 8}) {
    f.dlc = static_cast<uint8_t>(dlc);
    EXPECT_EQ(DecodeMitReply(motors, 2, f, nullptr, nullptr), Status::kWrongDlc) << dlc;
  }
  f.dlc = 6;
  f.id = 1;
  EXPECT_EQ(DecodeMitReply(motors, 2, f, nullptr, nullptr), Status::kUnknownId);
  EXPECT_EQ(
      DecodeMitReply(nullptr, 2, EncodeMitReply(kServo1, MitReply{}, nullptr), nullptr, nullptr),
      Status::kUnknownId);
}

TEST(MitRoundTrip, EveryRawCommandFieldSurvivesDecodeThenEncode) {
  // encode(decode(raw)) == raw for all 2^16 positions (and the 12-bit fields ride along).
  for (uint32_t raw = 0; raw < 65536; ++raw) {
    const uint32_t r12 = raw & 0xFFFU;
    Frame f = FrameOf(
        1, 8,
        {static_cast<uint8_t>(raw >> 8), static_cast<uint8_t>(raw), static_cast<uint8_t>(r12 >> 4),
         static_cast<uint8_t>(((r12 & 0xF) << 4) | (0xFFF - r12) >> 8),
         static_cast<uint8_t>(0xFFF - r12), static_cast<uint8_t>(r12 >> 4),
         static_cast<uint8_t>(((r12 & 0xF) << 4) | (r12 >> 8)), static_cast<uint8_t>(r12)});
    MitCommand d;
    MitSpecial s = MitSpecial::kNone;
    ASSERT_EQ(DecodeMitCommand(kServo1, f, &d, &s), Status::kOk);
    if (s != MitSpecial::kNone) {
      continue;
    }
    bool sat = false;
    const Frame g = EncodeMitCommand(kServo1, d, &sat);
    ASSERT_FALSE(sat) << raw;
    ASSERT_EQ(DataOf(g), DataOf(f)) << raw;
  }
}

TEST(MitRoundTrip, ValuesComeBackWithinHalfAStep) {
  // Half a position step = 8e6 / 65535 / 2 = 61.04 urad; half a torque step = 122.1 uN m.
  const MotorConfig motors[1] = {kServo1};
  for (int32_t p = -4000000; p <= 4000000; p += 7919) {
    const int32_t t = p / 8;
    MitReply d;
    ASSERT_EQ(DecodeMitReply(motors, 1, EncodeMitReply(kServo1, MitReply{1, p, p * 4, t}, nullptr),
                             &d, nullptr),
              Status::kOk);
    EXPECT_LE(std::abs(d.position_urad - p), 62) << p;
    EXPECT_LE(std::abs(d.velocity_urad_s - p * 4), 3908) << p;  // 32e6 / 4095 / 2 = 3907.2
    EXPECT_LE(std::abs(d.torque_unm - t), 123) << p;
  }
}

TEST(MotorConfig, DefaultsAreValidAndBrokenOnesAreNot) {
  EXPECT_TRUE(IsValid(kServo1));
  MotorConfig c = kServo1;
  c.node_id = 0;  // the master ID
  EXPECT_FALSE(IsValid(c));
  c = kServo1;
  c.kd_unm_s_per_rad = {5, 5};
  EXPECT_FALSE(IsValid(c));
  // An invalid range never divides by zero: it encodes to 0 and decodes to its min.
  const Frame f = EncodeMitCommand(c, MitCommand{}, nullptr);
  MitCommand d;
  ASSERT_EQ(DecodeMitCommand(c, f, &d, nullptr), Status::kOk);
  EXPECT_EQ(d.kd_unm_s_per_rad, 5);
}

}  // namespace
}  // namespace felis::can
