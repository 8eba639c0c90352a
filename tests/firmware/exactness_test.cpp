// SPDX-License-Identifier: MIT
// The tick-cost rewrites must not change a bit: the shift-based Atan2 normalisation, the
// branchy CORDIC loop, the branch-free RoundShiftRight and the 32-bit Isqrt64 against
// verbatim copies of the previous implementations; the early-stopping policy quantizer
// (StateIndexFromQuat) against the full posture, including postures on bin edges, where it
// has to finish the CORDIC.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "felis/fw/controller.hpp"

#include "felis/fw/fixed_math.hpp"
#include "felis/fw/posture.hpp"
#include "felis/fw/quaternion.hpp"
#include "felis/fw/state.hpp"
#include "golden_format.hpp"
#include "trace.hpp"

namespace felis::fw {
namespace {

// --- The previous implementations, copied unchanged (commit c5342d1). ---
constexpr uint32_t kOldAtanTable[31] = {
    536870912u, 316933406u, 167458907u, 85004756u, 42667331u, 21354465u, 10679838u, 5340245u,
    2670163u,   1335087u,   667544u,    333772u,   166886u,   83443u,    41722u,    20861u,
    10430u,     5215u,      2608u,      1304u,     652u,      326u,      163u,      81u,
    41u,        20u,        10u,        5u,        3u,        1u,        1u};

uint32_t OldAtan2(int32_t y, int32_t x) {
  if (x == 0 && y == 0) return 0;
  int64_t xl = x;
  int64_t yl = y;
  uint32_t offset = 0;
  if (xl < 0) {
    xl = -xl;
    yl = -yl;
    offset = 0x80000000u;
  }
  const int64_t ay = yl < 0 ? -yl : yl;
  const int64_t m = xl > ay ? xl : ay;
  const int msb = 63 - __builtin_clzll(static_cast<uint64_t>(m));
  const int shift = msb > 28 ? msb - 28 : 0;
  const int lshift = msb < 28 ? 28 - msb : 0;
  int32_t xi =
      static_cast<int32_t>(shift > 0 ? xl / (int64_t{1} << shift) : xl * (int64_t{1} << lshift));
  int32_t yi =
      static_cast<int32_t>(shift > 0 ? yl / (int64_t{1} << shift) : yl * (int64_t{1} << lshift));
  uint32_t z = 0;
  for (int i = 0; i < 30; ++i) {
    const int32_t sm = -static_cast<int32_t>(yi <= 0);
    const int32_t dx = ((yi >> i) ^ sm) - sm;
    const int32_t dy = ((xi >> i) ^ sm) - sm;
    const uint32_t um = static_cast<uint32_t>(sm);
    xi += dx;
    yi -= dy;
    z += (kOldAtanTable[i] ^ um) - um;
  }
  return z + offset;
}

int64_t OldRoundShiftRight(int64_t v, int n) {
  if (n <= 0) return v;
  const int64_t half = int64_t{1} << (n - 1);
  if (v >= 0) return (v + half) >> n;
  return -((-v + half) >> n);
}
// --- end of the copies ---

TEST(ExactnessTest, Atan2MatchesThePreviousImplementationBitForBit) {
  const int32_t edges[] = {0,
                           1,
                           -1,
                           2,
                           -2,
                           3,
                           1 << 28,
                           (1 << 28) - 1,
                           (1 << 29),
                           (1 << 29) - 1,
                           -(1 << 28),
                           1 << 30,
                           INT32_MAX,
                           INT32_MIN,
                           INT32_MIN + 1,
                           -(1 << 30)};
  for (const int32_t y : edges) {
    for (const int32_t x : edges) {
      ASSERT_EQ(Atan2(y, x).raw(), OldAtan2(y, x)) << y << "," << x;
    }
  }
  std::mt19937_64 rng(11);
  for (int i = 0; i < 400000; ++i) {
    // Every magnitude from 1 bit to 32 bits, both signs.
    const int32_t y = static_cast<int32_t>(static_cast<uint32_t>(rng())) >> (rng() % 32);
    const int32_t x = static_cast<int32_t>(static_cast<uint32_t>(rng())) >> (rng() % 32);
    ASSERT_EQ(Atan2(y, x).raw(), OldAtan2(y, x)) << y << "," << x;
  }
}

TEST(ExactnessTest, RoundShiftRightMatchesTheSignSplitForm) {
  std::mt19937_64 rng(12);
  const int64_t edges[] = {0, 1, -1, 2, -2, 3, -3, int64_t{1} << 40, -(int64_t{1} << 40)};
  for (int n = 1; n <= 62; ++n) {
    for (const int64_t v : edges) ASSERT_EQ(RoundShiftRight(v, n), OldRoundShiftRight(v, n));
    const int64_t half = int64_t{1} << (n - 1);
    for (int64_t d = -2; d <= 2; ++d) {  // the ties and their neighbours, both signs
      ASSERT_EQ(RoundShiftRight(half + d, n), OldRoundShiftRight(half + d, n)) << n << " " << d;
      ASSERT_EQ(RoundShiftRight(-half + d, n), OldRoundShiftRight(-half + d, n)) << n << " " << d;
    }
    for (int i = 0; i < 3000; ++i) {
      const int64_t v = static_cast<int64_t>(rng()) >> (1 + rng() % 62);  // |v| < 2^62
      ASSERT_EQ(RoundShiftRight(v, n), OldRoundShiftRight(v, n)) << v << " >> " << n;
    }
  }
}

TEST(ExactnessTest, NonWrappingQuantizerMatchesTheInt64Division) {
  std::mt19937_64 rng(16);
  for (int i = 0; i < 200000; ++i) {
    StateDim d;
    d.wrap = false;
    d.bins = static_cast<uint16_t>(2 + rng() % 64);
    d.lo = static_cast<int32_t>(static_cast<uint32_t>(rng()));
    d.width = 1 + static_cast<uint32_t>(rng() >> (32 + rng() % 32));
    const int32_t v = static_cast<int32_t>(static_cast<uint32_t>(rng()));
    const int64_t off = int64_t{v} - int64_t{d.lo};
    const int64_t bin = off < 0 ? 0 : off / int64_t{d.width};
    ASSERT_EQ(QuantizeDim(d, v), bin >= d.bins ? d.bins - 1 : bin) << v << " " << d.lo;
  }
}

TEST(ExactnessTest, Isqrt64IsExactAroundPerfectSquares) {
  std::mt19937_64 rng(13);
  auto check = [](uint64_t x) {
    const unsigned __int128 r = Isqrt64(x);
    ASSERT_LE(r * r, x) << x;
    ASSERT_GT((r + 1) * (r + 1), x) << x;
  };
  for (int i = 0; i < 200000; ++i) {
    const uint64_t r = rng() >> (32 + rng() % 32);  // any root below 2^32
    const uint64_t sq = r * r;
    check(sq);
    if (sq > 0) check(sq - 1);
    if (sq < UINT64_MAX) check(sq + 1);
    if (r < UINT32_MAX) check(sq + 2 * r);  // (r + 1)^2 - 1
  }
  for (uint64_t r = 0xFFFF0000u; r <= 0xFFFFFFFFu; r += 0x101) check(r * r + r);
}

TEST(ExactnessTest, Atan2CordicBoundHoldsAtEveryIteration) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < 20000; ++i) {
    const int32_t y = static_cast<int32_t>(static_cast<uint32_t>(rng())) >> (rng() % 32);
    const int32_t x = static_cast<int32_t>(static_cast<uint32_t>(rng())) >> (rng() % 32);
    const uint32_t finished = Atan2(y, x).raw();
    Atan2Cordic c(y, x);
    for (int n = 0; n <= kCordicIterations; ++n) {
      c.RunTo(n);
      const int64_t d = static_cast<int32_t>(finished - c.angle().raw());
      ASSERT_LE(d < 0 ? -d : d, int64_t{c.bound_lsb()}) << y << "," << x << " n=" << n;
    }
    EXPECT_EQ(c.bound_lsb(), 0u);
    EXPECT_EQ(c.angle().raw(), finished);
  }
}

uint32_t FullIndex(const StateSpace& s, const Quat& q, FeatureVector f) {
  const Posture p = PostureFromQuat(q);
  f.Set(Feature::kPsi, p.psi.Signed());
  f.Set(Feature::kTheta, p.theta.Signed());
  return StateIndex(s, f);
}

// A space with non-wrapping psi and theta dimensions whose edges are not at multiples of
// 11.25 deg, and a joint dimension, to exercise the signed-angle path.
StateSpace OddSpace() {
  StateSpace s;
  s.num_dims = 3;
  s.dim[0] = {Feature::kTheta, false, 7, BinaryAngle::FromDegrees(-70).Signed(), 1u << 27};
  s.dim[1] = {Feature::kPsi, false, 9, BinaryAngle::FromDegrees(-100).Signed(), 3u << 26};
  s.dim[2] = {Feature::kJoint1, false, 3, BinaryAngle::FromDegrees(-30).Signed(), 1u << 26};
  return s;
}

// Non-wrapping psi bins narrower than the early CORDIC's error, right at -180 deg: there an
// interval over the +-180 deg jump has equal end bins but not one bin inside.
StateSpace TinyBinsAt180() {
  StateSpace s;
  s.num_dims = 2;
  s.dim[0] = {Feature::kPsi, false, 3, INT32_MIN, 1000};
  s.dim[1] = {Feature::kTheta, true, 32, INT32_MIN, 1u << 27};
  return s;
}

TEST(ExactnessTest, EarlyStoppingQuantizerGivesTheFullIndex) {
  const StateSpace spaces[] = {PaperStateSpace(), OddSpace(), TinyBinsAt180()};
  ASSERT_GT(NumStates(spaces[1]), 0u);
  ASSERT_GT(NumStates(spaces[2]), 0u);
  std::mt19937_64 rng(15);
  std::uniform_int_distribution<uint32_t> any;
  for (const StateSpace& s : spaces) {
    FeatureVector f;
    f.Set(Feature::kJoint1, BinaryAngle::FromDegrees(10).Signed());
    // Bin edges of the space's own psi and theta dimensions.
    uint32_t psi_edges[40] = {};
    uint32_t theta_edges[40] = {};
    int n_psi = 0;
    int n_theta = 0;
    for (int d = 0; d < s.num_dims; ++d) {
      const StateDim& dim = s.dim[d];
      for (int k = 0; k <= dim.bins && k < 33; ++k) {
        const uint32_t e = static_cast<uint32_t>(dim.lo) + static_cast<uint32_t>(k) * dim.width;
        if (dim.feature == Feature::kPsi && n_psi < 40) psi_edges[n_psi++] = e;
        if (dim.feature == Feature::kTheta && n_theta < 40) theta_edges[n_theta++] = e;
      }
    }
    ASSERT_GT(n_psi, 0);
    ASSERT_GT(n_theta, 0);
    for (int i = 0; i < 30000; ++i) {
      // Random attitudes, and attitudes within a few LSB of a psi and/or theta bin edge,
      // where the early stop must not decide.
      BinaryAngle psi = BinaryAngle::FromRaw(any(rng));
      BinaryAngle theta = BinaryAngle::FromRaw(any(rng) / 2 - 0x40000000u);
      const uint32_t jitter = any(rng) % 4096 - 2048;
      if (i % 4 == 1 || i % 4 == 3) psi = BinaryAngle::FromRaw(psi_edges[i % n_psi] + jitter);
      if (i % 4 == 2 || i % 4 == 3) {
        const BinaryAngle t = BinaryAngle::FromRaw(theta_edges[(i / 4) % n_theta] + jitter);
        if (t.Signed() > -0x40000000 && t.Signed() < 0x40000000) theta = t;  // |theta| < 90
      }
      const Quat q = FromPsiTheta(psi, theta);
      ASSERT_EQ(StateIndexFromQuat(s, q, f), FullIndex(s, q, f)) << i;
    }
    // Upside down (psi ~ +-180 deg, the signed jump) and lying on a side.
    for (int32_t d = -4000; d <= 4000; d += 7) {
      const Quat q = FromPsiTheta(BinaryAngle::FromRaw(0x80000000u + d), BinaryAngle::FromRaw(d));
      ASSERT_EQ(StateIndexFromQuat(s, q, f), FullIndex(s, q, f)) << d;
    }
  }
}

// The recorded fall through two controllers, telemetry posture every tick (1) and every
// 10th (the default): every decision and command is the same, the default's psi/theta are
// the every-tick values of the last tick % 10 == 0, and the every-tick posture is the
// posture of the telemetry quaternion.
TEST(ExactnessTest, DecimatedTelemetryPostureChangesNoDecision) {
  std::ifstream in(test::DataPath("golden_fall_180.bin"), std::ios::binary);
  const std::vector<uint8_t> file((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  golden::FileView v;
  ASSERT_TRUE(golden::ParseFile(file.data(), file.size(), &v));
  ControllerConfig every = DefaultControllerConfig();
  ASSERT_EQ(every.posture_every_ticks, 10);
  every.posture_every_ticks = 1;
  Controller a(every);
  Controller b(DefaultControllerConfig());
  ASSERT_EQ(a.Start(v.table, v.table_bytes), QTableError::kOk);
  ASSERT_EQ(b.Start(v.table, v.table_bytes), QTableError::kOk);
  std::vector<Posture> every_tick;
  int policy_ticks = 0;
  for (uint32_t i = 0; i < v.num_records; ++i) {
    const TickInputs ti =
        golden::DecodeInputs(v.records + size_t{i} * (golden::kInputBytes + golden::kOutputBytes));
    const TickOutputs oa = a.Step(ti);
    const TickOutputs ob = b.Step(ti);
    const Telemetry& ta = oa.telemetry;
    const Telemetry& tb = ob.telemetry;
    ASSERT_EQ(oa.servo_update, ob.servo_update) << i;
    for (int s = 0; s < kNumServos; ++s) {
      ASSERT_EQ(oa.cmd[s].velocity_rad_s.raw(), ob.cmd[s].velocity_rad_s.raw()) << i;
      ASSERT_EQ(oa.cmd[s].target.raw(), ob.cmd[s].target.raw()) << i;
      ASSERT_EQ(oa.cmd[s].enabled, ob.cmd[s].enabled) << i;
    }
    ASSERT_EQ(ta.phase, tb.phase) << i;
    ASSERT_EQ(ta.action, tb.action) << i;
    ASSERT_EQ(ta.state_index, tb.state_index) << i;
    ASSERT_EQ(ta.flags, tb.flags) << i;
    for (int k = 0; k < 4; ++k) ASSERT_EQ(ta.quat[k].raw(), tb.quat[k].raw()) << i;
    const Posture p = PostureFromQuat({ta.quat[0], ta.quat[1], ta.quat[2], ta.quat[3]});
    ASSERT_EQ(ta.psi.raw(), p.psi.raw()) << i;
    ASSERT_EQ(ta.theta.raw(), p.theta.raw()) << i;
    every_tick.push_back(p);
    const Posture& last = every_tick[i - tb.tick % 10];
    ASSERT_EQ(tb.psi.raw(), last.psi.raw()) << i;
    ASSERT_EQ(tb.theta.raw(), last.theta.raw()) << i;
    if (ta.phase == Phase::kFalling && (tb.tick - a.release_tick()) % 100 == 0) ++policy_ticks;
  }
  EXPECT_GE(policy_ticks, 8);  // the fall made decisions
}

}  // namespace
}  // namespace felis::fw
