// SPDX-License-Identifier: MIT
// IMU, telemetry and lockstep frames (hand-written byte layouts), the decoder's dispatch and its
// error counters, and the integer scaling helpers.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "felis/can/decoder.hpp"
#include "felis/can/messages.hpp"
#include "felis/can/scaling.hpp"
#include "frame_bytes.hpp"

namespace felis::can {
namespace {


TEST(Scaling, EndsMidAndSaturation) {
  const Range r{-1000, 1000};
  bool sat = false;
  EXPECT_EQ(Quantize(-1000, r, 12, &sat), 0U);
  EXPECT_EQ(Quantize(1000, r, 12, &sat), 4095U);
  EXPECT_EQ(Quantize(0, r, 12, &sat), 2048U);  // 2047.5 rounds up
  EXPECT_FALSE(sat);
  EXPECT_EQ(Quantize(1001, r, 12, &sat), 4095U);
  EXPECT_TRUE(sat);
  sat = false;
  EXPECT_EQ(Quantize(INT32_MIN, r, 16, &sat), 0U);
  EXPECT_TRUE(sat);
  EXPECT_EQ(Dequantize(0, r, 12), -1000);
  EXPECT_EQ(Dequantize(4095, r, 12), 1000);
  EXPECT_EQ(Dequantize(99999, r, 12), 1000);  // raw beyond the field width clamps
}

TEST(Scaling, FullInt32RangeDoesNotOverflow) {
  const Range r{INT32_MIN, INT32_MAX};
  EXPECT_EQ(Quantize(INT32_MIN, r, 16, nullptr), 0U);
  EXPECT_EQ(Quantize(INT32_MAX, r, 16, nullptr), 65535U);
  EXPECT_EQ(Dequantize(65535, r, 16), INT32_MAX);
  EXPECT_EQ(Dequantize(0, r, 16), INT32_MIN);
}

TEST(Scaling, InvalidRangeIsDefined) {
  EXPECT_EQ(Quantize(5, Range{3, 3}, 12, nullptr), 0U);
  EXPECT_EQ(Dequantize(7, Range{4, -4}, 12), 4);
}

// seq 0x1234, x = -1 (FF FF), y = 0x0102, z = -32767 (0x8001).
TEST(Imu, GyroAndAccelLayout) {
  ImuVector v{0x1234, {-1, 0x0102, -32767}};
  const Bytes want{0x34, 0x12, 0xFF, 0xFF, 0x02, 0x01, 0x01, 0x80};
  const Frame g = EncodeImuGyro(v);
  const Frame a = EncodeImuAccel(v);
  EXPECT_EQ(g.id, 0x020U);
  EXPECT_EQ(a.id, 0x021U);
  EXPECT_EQ(g.dlc, 8);
  EXPECT_EQ(DataOf(g), want);
  EXPECT_EQ(DataOf(a), want);
  ImuVector d;
  ASSERT_EQ(DecodeImuAccel(a, &d), Status::kOk);
  EXPECT_EQ(d.seq, 0x1234);
  EXPECT_EQ(d.raw[0], -1);
  EXPECT_EQ(d.raw[1], 0x0102);
  EXPECT_EQ(d.raw[2], -32767);
}

TEST(Imu, RejectsInvalidSampleWrongDlcAndCrossedIds) {
  ImuVector keep{7, {1, 2, 3}};
  EXPECT_EQ(DecodeImuGyro(FrameOf(0x020, 8, {0, 0, 0, 0, 0x00, 0x80, 0, 0}), &keep),
            Status::kOutOfRange);
  EXPECT_EQ(keep.seq, 7);  // untouched on error
  EXPECT_EQ(DecodeImuGyro(FrameOf(0x020, 7, {}), &keep), Status::kWrongDlc);
  EXPECT_EQ(DecodeImuGyro(FrameOf(0x021, 8, {}), &keep), Status::kUnknownId);
  EXPECT_EQ(DecodeImuAccel(FrameOf(0x020, 8, {}), &keep), Status::kUnknownId);
}

TEST(Telemetry, StatusLayoutAndRanges) {
  TelemetryStatus s{0xBEEF, WirePhase::kFault, kFaultImuStale | kFaultServo2Stale, 0x01020304};
  const Frame f = Encode(s);
  EXPECT_EQ(f.id, 0x100U);
  EXPECT_EQ(DataOf(f), (Bytes{0xEF, 0xBE, 0x03, 0x05, 0x04, 0x03, 0x02, 0x01}));
  TelemetryStatus d;
  ASSERT_EQ(Decode(f, &d), Status::kOk);
  EXPECT_EQ(d.phase, WirePhase::kFault);
  EXPECT_EQ(d.fault_flags, 0x05);
  EXPECT_EQ(d.time_ms, 0x01020304U);
  Frame bad = f;
  bad.data[2] = 4;  // no phase 4
  EXPECT_EQ(Decode(bad, &d), Status::kOutOfRange);
  bad = f;
  bad.data[3] = 0x40;  // reserved flag bit
  EXPECT_EQ(Decode(bad, &d), Status::kOutOfRange);
  bad = f;
  bad.dlc = 4;
  EXPECT_EQ(Decode(bad, &d), Status::kWrongDlc);
}

TEST(Telemetry, AttitudeLayoutAndRanges) {
  TelemetryAttitude a{-32768, 16384, 1023, 24};
  const Frame f = Encode(a);
  EXPECT_EQ(f.id, 0x101U);
  EXPECT_EQ(DataOf(f), (Bytes{0x00, 0x80, 0x00, 0x40, 0xFF, 0x03, 24, 0}));
  TelemetryAttitude d;
  ASSERT_EQ(Decode(f, &d), Status::kOk);
  EXPECT_EQ(d.psi_bam16, -32768);  // -180 deg is a valid binary angle (unlike IMU 0x8000)
  EXPECT_EQ(d.state_index, 1023);
  Frame bad = f;
  bad.data[7] = 0x01;  // reserved byte
  EXPECT_EQ(Decode(bad, &d), Status::kOutOfRange);
  bad = f;
  bad.data[6] = 25;  // no action 25
  EXPECT_EQ(Decode(bad, &d), Status::kOutOfRange);
  bad.data[6] = kNoAction;
  EXPECT_EQ(Decode(bad, &d), Status::kOk);
}

TEST(Telemetry, ServoAndBusRoundTrip) {
  TelemetryServo s{{-100, 200}, {-3000, 10470}};
  TelemetryServo ds;
  const Frame fs = Encode(s);
  EXPECT_EQ(DataOf(fs), (Bytes{0x9C, 0xFF, 0xC8, 0x00, 0x48, 0xF4, 0xE6, 0x28}));
  ASSERT_EQ(Decode(fs, &ds), Status::kOk);
  EXPECT_EQ(ds.command_mrad_s[1], 10470);
  TelemetryBus b{1, 2, 3, 0xFFFF};
  TelemetryBus db;
  ASSERT_EQ(Decode(Encode(b), &db), Status::kOk);
  EXPECT_EQ(db.lost_frames, 0xFFFF);
  EXPECT_EQ(Decode(FrameOf(0x103, 9, {}), &db), Status::kWrongDlc);
}

TEST(Lockstep, FramesLayoutAndRanges) {
  const Frame s = Encode(LockstepSync{0x00010203, 4});
  EXPECT_EQ(s.id, 0x7F0U);
  EXPECT_EQ(s.dlc, 5);
  EXPECT_EQ(DataOf(s), (Bytes{0x03, 0x02, 0x01, 0x00, 4, 0, 0, 0}));
  LockstepDone done;
  const Frame d = Encode(LockstepDone{7, 2, WirePhase::kFalling});
  EXPECT_EQ(d.dlc, 6);
  ASSERT_EQ(Decode(d, &done), Status::kOk);
  EXPECT_EQ(done.step, 7U);
  EXPECT_EQ(done.phase, WirePhase::kFalling);
  Frame bad = d;
  bad.data[5] = 9;
  EXPECT_EQ(Decode(bad, &done), Status::kOutOfRange);

  LockstepControl c{LockstepOp::kStart, kLockstepVersion, LockstepMode::kRealTime, 42};
  const Frame fc = Encode(c);
  EXPECT_EQ(DataOf(fc), (Bytes{2, 1, 1, 0, 42, 0, 0, 0}));
  LockstepControl dc;
  ASSERT_EQ(Decode(fc, &dc), Status::kOk);
  EXPECT_EQ(dc.run_id, 42U);
  for (int byte : {0, 1, 2, 3}) {
    for (int v : {0, 5, 2, 1}) {
      bad = fc;
      bad.data[byte] = static_cast<uint8_t>(v);
      const bool valid = (byte == 0 && v >= 1 && v <= 4) || (byte == 1 && v == 1) ||
                         (byte == 2 && v <= 1) || (byte == 3 && v == 0);
      EXPECT_EQ(Decode(bad, &dc), valid ? Status::kOk : Status::kOutOfRange) << byte << " " << v;
    }
  }
}

TEST(Decoder, DispatchesEveryKindAndCountsEveryErrorClass) {
  const MotorConfig motors[2] = {DefaultServoConfig(1), DefaultServoConfig(2)};
  Decoder dec(motors, 2);
  Message m;
  ASSERT_EQ(dec.Decode(EncodeMitCommand(motors[1], MitCommand{}, nullptr), &m), Status::kOk);
  EXPECT_EQ(m.kind, Kind::kMitCommand);
  EXPECT_EQ(m.motor_index, 1U);
  ASSERT_EQ(dec.Decode(EncodeMitSpecial(motors[0], MitSpecial::kSetZero), &m), Status::kOk);
  EXPECT_EQ(m.kind, Kind::kMitSpecial);
  EXPECT_EQ(m.mit_special, MitSpecial::kSetZero);
  ASSERT_EQ(dec.Decode(EncodeMitReply(motors[1], MitReply{}, nullptr), &m), Status::kOk);
  EXPECT_EQ(m.kind, Kind::kMitReply);
  EXPECT_EQ(m.motor_index, 1U);
  ASSERT_EQ(dec.Decode(EncodeImuGyro(ImuVector{}), &m), Status::kOk);
  EXPECT_EQ(m.kind, Kind::kImuGyro);
  ASSERT_EQ(dec.Decode(Encode(TelemetryBus{}), &m), Status::kOk);
  EXPECT_EQ(m.kind, Kind::kTelemetryBus);
  ASSERT_EQ(dec.Decode(Encode(LockstepSync{}), &m), Status::kOk);
  EXPECT_EQ(m.kind, Kind::kLockstepSync);
  EXPECT_EQ(dec.counters().ok, 6U);
  EXPECT_EQ(dec.counters().Errors(), 0U);

  EXPECT_EQ(dec.Decode(FrameOf(0x003, 8, {}), &m), Status::kUnknownId);  // no servo 3
  EXPECT_EQ(m.kind, Kind::kNone);
  EXPECT_EQ(dec.Decode(FrameOf(0x800, 8, {}), &m), Status::kUnknownId);  // not 11-bit
  EXPECT_EQ(dec.Decode(FrameOf(0x021, 9, {}), &m), Status::kWrongDlc);   // DLC > 8
  EXPECT_EQ(dec.Decode(FrameOf(0x001, 6, {}), &m), Status::kWrongDlc);
  EXPECT_EQ(dec.Decode(FrameOf(0x021, 8, {0, 0, 0, 0x80}), &m), Status::kOutOfRange);
  EXPECT_EQ(dec.Decode(FrameOf(0x000, 6, {0x07}), nullptr), Status::kUnknownId);  // node 7
  EXPECT_EQ(dec.counters().unknown_id, 3U);
  EXPECT_EQ(dec.counters().wrong_dlc, 2U);
  EXPECT_EQ(dec.counters().out_of_range, 1U);
  EXPECT_EQ(dec.counters().ok, 6U);
  EXPECT_STREQ(StatusName(Status::kOutOfRange), "out_of_range");
}

TEST(Decoder, EveryIdOutsideThePlanIsUnknownAndEveryWrongDlcIsRejected) {
  const MotorConfig motors[2] = {DefaultServoConfig(1), DefaultServoConfig(2)};
  struct Known {
    uint32_t id;
    uint8_t dlc;
  };
  const Known known[] = {{0x000, 6}, {0x001, 8}, {0x002, 8}, {0x020, 8}, {0x021, 8}, {0x100, 8},
                         {0x101, 8}, {0x102, 8}, {0x103, 8}, {0x7F0, 5}, {0x7F1, 6}, {0x7F2, 8}};
  Decoder dec(motors, 2);
  uint32_t unknown = 0;
  for (uint32_t id = 0; id <= 0x7FF; ++id) {
    const Known* k = nullptr;
    for (const Known& c : known) {
      if (c.id == id) {
        k = &c;
      }
    }
    for (int dlc = 0; dlc <= 15; ++dlc) {
      const Status s = dec.Decode(FrameOf(id, static_cast<uint8_t>(dlc), {}), nullptr);
      if (k == nullptr) {
        ASSERT_EQ(s, Status::kUnknownId) << id << " " << dlc;
        ++unknown;
      } else if (dlc != k->dlc) {
        ASSERT_EQ(s, Status::kWrongDlc) << id << " " << dlc;
      }
    }
  }
  // Plus one: the all-zero reply on 0x000 names node 0, which is no servo.
  EXPECT_EQ(dec.counters().unknown_id, unknown + 1);
  EXPECT_EQ(unknown, (2048U - 12U) * 16U);
  EXPECT_EQ(dec.counters().wrong_dlc, 12U * 15U);
}

}  // namespace
}  // namespace felis::can
