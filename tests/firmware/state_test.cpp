// SPDX-License-Identifier: MIT
// The state quantizer: bin edges, wrap-around at +-180 deg, known postures, N dimensions.
#include "felis/fw/state.hpp"

#include <gtest/gtest.h>

#include "felis/fw/angle.hpp"
#include "felis/fw/posture.hpp"
#include "felis/fw/quaternion.hpp"

namespace felis::fw {
namespace {

int32_t Deg(int32_t d) {
  return BinaryAngle::FromDegrees(d).Signed();
}
// Degrees in hundredths, for edges that are not whole degrees.
int32_t CentiDeg(int64_t cd) {
  return BinaryAngle::FromRaw(
             static_cast<uint32_t>(static_cast<uint64_t>(cd * (int64_t{1} << 32) / 36000)))
      .Signed();
}

TEST(StateTest, PaperSpaceHas1024States) {
  const StateSpace s = PaperStateSpace();
  EXPECT_EQ(NumStates(s), 1024u);
  EXPECT_EQ(s.dim[0].feature, Feature::kPsi);
  EXPECT_EQ(s.dim[1].feature, Feature::kTheta);
}

TEST(StateTest, BinEdgesOfTheAngleDimension) {
  const StateDim d = PaperStateSpace().dim[0];
  // Bin i covers [-180 + 11.25 i, -180 + 11.25 (i + 1)) deg.
  EXPECT_EQ(QuantizeDim(d, INT32_MIN), 0);                  // -180 exactly
  EXPECT_EQ(QuantizeDim(d, INT32_MIN + (1 << 27) - 1), 0);  // just below the first edge
  EXPECT_EQ(QuantizeDim(d, INT32_MIN + (1 << 27)), 1);
  EXPECT_EQ(QuantizeDim(d, -1), 15);  // just below 0
  EXPECT_EQ(QuantizeDim(d, 0), 16);   // 0 deg starts bin 16
  EXPECT_EQ(QuantizeDim(d, CentiDeg(1125) - 1), 16);
  EXPECT_EQ(QuantizeDim(d, CentiDeg(1125)), 17);
  EXPECT_EQ(QuantizeDim(d, INT32_MAX), 31);  // just below +180
  for (int i = 0; i < 32; ++i) {
    const int64_t lo = int64_t{INT32_MIN} + int64_t{i} * (1 << 27);
    EXPECT_EQ(QuantizeDim(d, static_cast<int32_t>(lo)), i);
    EXPECT_EQ(QuantizeDim(d, static_cast<int32_t>(lo + (1 << 27) - 1)), i);
  }
}

TEST(StateTest, WrapsAroundAt180) {
  const StateDim d = PaperStateSpace().dim[0];
  // +180 and -180 are one angle: the same bin; 179.9 is the last bin, -179.9 the first.
  EXPECT_EQ(QuantizeDim(d, BinaryAngle::FromDegrees(180).Signed()), 0);
  EXPECT_EQ(QuantizeDim(d, BinaryAngle::FromDegrees(-180).Signed()), 0);
  EXPECT_EQ(QuantizeDim(d, CentiDeg(17990)), 31);
  EXPECT_EQ(QuantizeDim(d, CentiDeg(-17990)), 0);
  EXPECT_EQ(QuantizeDim(d, BinaryAngle::FromDegrees(540).Signed()), 0);
  // A wrapping dimension that does not start at -180: bins still tile the circle.
  StateDim shifted = d;
  shifted.lo = Deg(-90);
  EXPECT_EQ(QuantizeDim(shifted, Deg(-90)), 0);
  EXPECT_EQ(QuantizeDim(shifted, Deg(-91)), 31);  // wraps to the last bin
  EXPECT_EQ(QuantizeDim(shifted, Deg(180)), 24);  // 270 deg past lo
}

TEST(StateTest, NonWrappingDimensionClamps) {
  StateDim rate;
  rate.feature = Feature::kRollRate;
  rate.wrap = false;
  rate.bins = 8;
  rate.lo = -8 * 65536;  // -8 rad/s in Q16
  rate.width = 2 * 65536;
  EXPECT_EQ(QuantizeDim(rate, INT32_MIN), 0);
  EXPECT_EQ(QuantizeDim(rate, -8 * 65536 - 1), 0);
  EXPECT_EQ(QuantizeDim(rate, -8 * 65536), 0);
  EXPECT_EQ(QuantizeDim(rate, -6 * 65536 - 1), 0);
  EXPECT_EQ(QuantizeDim(rate, -6 * 65536), 1);
  EXPECT_EQ(QuantizeDim(rate, 0), 4);
  EXPECT_EQ(QuantizeDim(rate, 8 * 65536 - 1), 7);
  EXPECT_EQ(QuantizeDim(rate, INT32_MAX), 7);
}

TEST(StateTest, KnownPosturesMapToKnownStates) {
  const StateSpace s = PaperStateSpace();
  struct Case {
    int psi_deg, theta_deg;
    uint32_t index;
  } cases[] = {
      {180, 0, 0 * 32 + 16},  // upside down: psi bin 0 (wrapped), theta bin 16
      {0, 0, 16 * 32 + 16},   // on its feet
      {90, 0, 24 * 32 + 16},  // on its left side
      {-90, 0, 8 * 32 + 16},
      {0, -30, 16 * 32 + 13},  // head down 30 deg: [-33.75, -22.5) is bin 13
      {45, 60, 20 * 32 + 21},
  };
  for (const Case& c : cases) {
    // Through the quaternion and the posture extraction, as the controller does it (the
    // extraction error is far below a bin; the test angles sit inside their bins).
    const Quat q =
        FromPsiTheta(BinaryAngle::FromDegrees(c.psi_deg), BinaryAngle::FromDegrees(c.theta_deg));
    const Posture p = PostureFromQuat(q);
    FeatureVector f;
    const BinaryAngle nudge = BinaryAngle::FromRaw(1u << 20);  // off the exact edge
    f.Set(Feature::kPsi, (p.psi + nudge).Signed());
    f.Set(Feature::kTheta, (p.theta + nudge).Signed());
    EXPECT_EQ(StateIndex(s, f), c.index) << c.psi_deg << "," << c.theta_deg;
  }
}

TEST(StateTest, MoreDimensionsUseTheSameCode) {
  StateSpace s = PaperStateSpace();
  s.num_dims = 4;
  s.dim[2] = StateDim{Feature::kJoint1, false, 5, Deg(-100), static_cast<uint32_t>(Deg(40))};
  s.dim[3] = StateDim{Feature::kRollRate, false, 4, -8 * 65536, 4 * 65536};
  EXPECT_EQ(NumStates(s), 1024u * 5 * 4);
  FeatureVector f;
  f.Set(Feature::kPsi, Deg(1));
  f.Set(Feature::kTheta, Deg(1));
  f.Set(Feature::kJoint1, Deg(-50));     // bin 1 of [-100, 100) in 40 deg
  f.Set(Feature::kRollRate, 5 * 65536);  // bin 3
  EXPECT_EQ(StateIndex(s, f), ((16u * 32 + 16) * 5 + 1) * 4 + 3);
}

TEST(StateTest, InvalidSpacesHaveNoStates) {
  StateSpace s = PaperStateSpace();
  s.dim[1].width = 1u << 26;  // 32 bins no longer tile the circle
  EXPECT_EQ(NumStates(s), 0u);
  s = PaperStateSpace();
  s.dim[0].bins = 0;
  EXPECT_EQ(NumStates(s), 0u);
  s = PaperStateSpace();
  s.dim[0].feature = static_cast<Feature>(0);
  EXPECT_EQ(NumStates(s), 0u);
  s = PaperStateSpace();
  s.num_dims = 0;
  EXPECT_EQ(NumStates(s), 0u);
  s.num_dims = kMaxStateDims + 1;
  EXPECT_EQ(NumStates(s), 0u);
}

}  // namespace
}  // namespace felis::fw
