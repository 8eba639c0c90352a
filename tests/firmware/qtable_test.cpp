// SPDX-License-Identifier: MIT
// The Q-table format: round trip, every single-byte corruption rejected, wrong dimensions
// rejected, argmax ties, CRC check value.
#include "felis/fw/qtable.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "felis/fw/angle.hpp"

namespace felis::fw {
namespace {

QTableSpec SmallSpec(uint8_t value_type) {
  QTableSpec spec;
  spec.space.num_dims = 2;
  spec.space.dim[0] = StateDim{Feature::kPsi, true, 4, INT32_MIN, 1u << 30};
  spec.space.dim[1] = StateDim{Feature::kTheta, true, 2, INT32_MIN, 1u << 31};
  spec.value_type = value_type;
  spec.num_levels = 3;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < 3; ++l)
      spec.levels_ba[s][l] = BinaryAngle::FromDegrees((l - 1) * 45 * (s + 1)).Signed();
  }
  spec.scale_q16 = 1 << 12;
  return spec;
}

std::vector<int16_t> Values(size_t n, bool small) {
  std::vector<int16_t> v(n);
  for (size_t i = 0; i < n; ++i) {
    const int x = static_cast<int>((i * 7919 + 13) % 251) - 125;
    v[i] = static_cast<int16_t>(small ? x : x * 211);
  }
  return v;
}

std::vector<uint8_t> Write(const QTableSpec& spec, const std::vector<int16_t>& v) {
  std::vector<uint8_t> out(QTableBytes(spec));
  EXPECT_EQ(WriteQTable(spec, v.data(), v.size(), out.data(), out.size()), out.size());
  return out;
}

TEST(QTableTest, Crc32CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
  // Continuation equals one pass.
  const uint32_t part = Crc32(reinterpret_cast<const uint8_t*>(s), 4);
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(s) + 4, 5, part), 0xCBF43926u);
}

TEST(QTableTest, RoundTripInt16AndInt8) {
  for (const uint8_t type : {kValueInt16, kValueInt8}) {
    const QTableSpec spec = SmallSpec(type);
    const auto values = Values(8 * 9, type == kValueInt8);
    const auto bytes = Write(spec, values);
    EXPECT_EQ(bytes.size(), 24 + 2 * 12 + 4 * 2 * 3 + 72 * type + 4);
    QTable t;
    ASSERT_EQ(ParseQTable(bytes.data(), bytes.size(), &t), QTableError::kOk);
    EXPECT_EQ(t.num_states, 8u);
    EXPECT_EQ(t.num_actions, 9);
    EXPECT_EQ(t.num_levels, 3);
    EXPECT_EQ(t.scale_q16, 1 << 12);
    EXPECT_EQ(t.space.dim[0].bins, 4);
    EXPECT_EQ(t.space.dim[1].width, 1u << 31);
    EXPECT_TRUE(t.space.dim[1].wrap);
    for (uint32_t s = 0; s < 8; ++s) {
      for (uint16_t a = 0; a < 9; ++a) EXPECT_EQ(QValue(t, s, a), values[s * 9 + a]);
    }
    // Action a = l0 * 3 + l1: action 5 is servo 0 level 1, servo 1 level 2.
    EXPECT_EQ(ActionTarget(t, 5, 0), BinaryAngle::FromDegrees(0));
    EXPECT_EQ(ActionTarget(t, 5, 1), BinaryAngle::FromDegrees(90));
    EXPECT_EQ(ActionTarget(t, 6, 0), BinaryAngle::FromDegrees(45));
    EXPECT_EQ(ActionTarget(t, 6, 1), BinaryAngle::FromDegrees(-90));
  }
}

TEST(QTableTest, EverySingleByteCorruptionIsRejected) {
  const QTableSpec spec = SmallSpec(kValueInt8);
  const auto good = Write(spec, Values(72, true));
  auto bytes = good;
  QTable t;
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (int v = 0; v < 256; ++v) {
      if (v == good[i]) continue;
      bytes[i] = static_cast<uint8_t>(v);
      ASSERT_NE(ParseQTable(bytes.data(), bytes.size(), &t), QTableError::kOk)
          << "byte " << i << " = " << v;
      EXPECT_EQ(t.num_states, 0u);
    }
    bytes[i] = good[i];
  }
  // Truncated or extended files too.
  EXPECT_NE(ParseQTable(good.data(), good.size() - 1, &t), QTableError::kOk);
  auto longer = good;
  longer.push_back(0);
  EXPECT_NE(ParseQTable(longer.data(), longer.size(), &t), QTableError::kOk);
  EXPECT_EQ(ParseQTable(good.data(), 10, &t), QTableError::kTooSmall);
  EXPECT_EQ(ParseQTable(nullptr, 0, &t), QTableError::kTooSmall);
}

// Re-seal a modified header with a valid CRC, so only the semantic checks can refuse it.
void Reseal(std::vector<uint8_t>* b) {
  const uint32_t crc = Crc32(b->data(), b->size() - 4);
  for (int k = 0; k < 4; ++k) (*b)[b->size() - 4 + k] = static_cast<uint8_t>(crc >> (8 * k));
}

TEST(QTableTest, WrongDimensionsAreRejectedEvenWithAValidCrc) {
  const auto good = Write(SmallSpec(kValueInt16), Values(72, false));
  QTable t;
  auto b = good;
  b[12] = 9;  // num_states 9 != 4 * 2
  Reseal(&b);
  EXPECT_NE(ParseQTable(b.data(), b.size(), &t), QTableError::kOk);
  b = good;
  b[24 + 2] = 3;  // psi bins 3: does not tile the circle, 3 * 2 != 8
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadDims);
  b = good;
  b[10] = 3;  // three servos: not this robot
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadActions);
  b = good;
  b[16] = 10;  // num_actions != levels^servos
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadActions);
  b = good;
  b[24] = 0;  // unknown feature
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadDims);
  b = good;
  b[8] = 3;  // three dims declared: header size no longer matches
  Reseal(&b);
  EXPECT_NE(ParseQTable(b.data(), b.size(), &t), QTableError::kOk);
  b = good;
  b[20] = b[21] = b[22] = b[23] = 0;  // scale 0
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadField);
  b = good;
  b[4] = 2;  // a future version
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadVersion);
}

TEST(QTableTest, ArgmaxBreaksTiesTowardTheLowestAction) {
  const QTableSpec spec = SmallSpec(kValueInt16);
  std::vector<int16_t> v(72, 0);
  // State 0: all equal -> action 0. State 1: max 7 at actions 3 and 8 -> 3.
  // State 2: unique max at 8. State 3: all INT16_MIN -> 0. State 4: max at 0 and 8 -> 0.
  v[1 * 9 + 3] = 7;
  v[1 * 9 + 8] = 7;
  v[1 * 9 + 5] = 6;
  v[2 * 9 + 8] = 1;
  for (int a = 0; a < 9; ++a) v[3 * 9 + a] = INT16_MIN;
  for (int a = 0; a < 9; ++a) v[4 * 9 + a] = -5;
  v[4 * 9 + 0] = 100;
  v[4 * 9 + 8] = 100;
  const auto bytes = Write(spec, v);
  QTable t;
  ASSERT_EQ(ParseQTable(bytes.data(), bytes.size(), &t), QTableError::kOk);
  EXPECT_EQ(ArgmaxAction(t, 0), 0);
  EXPECT_EQ(ArgmaxAction(t, 1), 3);
  EXPECT_EQ(ArgmaxAction(t, 2), 8);
  EXPECT_EQ(ArgmaxAction(t, 3), 0);
  EXPECT_EQ(ArgmaxAction(t, 4), 0);
  EXPECT_EQ(ArgmaxAction(t, 99), 0);  // out of range: defined
}

TEST(QTableTest, WriterRefusesBadInput) {
  QTableSpec spec = SmallSpec(kValueInt8);
  auto values = Values(72, false);  // do not fit int8
  std::vector<uint8_t> out(QTableBytes(spec));
  EXPECT_EQ(WriteQTable(spec, values.data(), values.size(), out.data(), out.size()), 0u);
  values = Values(72, true);
  EXPECT_EQ(WriteQTable(spec, values.data(), 71, out.data(), out.size()), 0u);
  EXPECT_EQ(WriteQTable(spec, values.data(), 72, out.data(), out.size() - 1), 0u);
  spec.space.dim[0].bins = 3;
  EXPECT_EQ(QTableBytes(spec), 0u);
}

TEST(QTableTest, PaperSizedTableFitsAndParses) {
  QTableSpec spec;
  spec.space = PaperStateSpace();
  spec.num_levels = 5;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < 5; ++l)
      spec.levels_ba[s][l] = BinaryAngle::FromDegrees((l - 2) * 45).Signed();
  }
  std::vector<int16_t> v(1024 * 25);
  for (size_t i = 0; i < v.size(); ++i)
    v[i] = static_cast<int16_t>(i % 25 == (i / 25) % 25 ? 1 : 0);
  const auto bytes = Write(spec, v);
  EXPECT_EQ(bytes.size(), 24u + 24 + 40 + 1024 * 25 * 2 + 4);
  QTable t;
  ASSERT_EQ(ParseQTable(bytes.data(), bytes.size(), &t), QTableError::kOk);
  for (uint32_t s = 0; s < 1024; s += 37) EXPECT_EQ(ArgmaxAction(t, s), s % 25);
}

}  // namespace
}  // namespace felis::fw

namespace felis::fw {
namespace {

// Random headers with a valid CRC: the parser either refuses them or yields a table whose
// every (state, action) lies inside the buffer (ASan in the host-asan preset checks reads).
TEST(QTableTest, RandomResealedHeadersNeverGiveAnOutOfBoundsTable) {
  const QTableSpec spec = SmallSpec(kValueInt16);
  const auto good = Write(spec, Values(72, false));
  std::mt19937 rng(11);
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    auto b = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      b[4 + rng() % 60] = static_cast<uint8_t>(rng());  // header, dims, levels
    }
    if (rng() % 4 == 0) b.resize(24 + rng() % (good.size() + 40));
    if (b.size() < 4) continue;
    const uint32_t crc = Crc32(b.data(), b.size() - 4);
    for (int k = 0; k < 4; ++k) b[b.size() - 4 + k] = static_cast<uint8_t>(crc >> (8 * k));
    QTable t;
    if (ParseQTable(b.data(), b.size(), &t) != QTableError::kOk) continue;
    ++accepted;
    const size_t end = static_cast<size_t>(t.values - b.data()) +
                       size_t{t.num_states} * t.num_actions * t.value_type;
    ASSERT_EQ(end + 4, b.size());
    ASSERT_EQ(NumStates(t.space), t.num_states);
    for (uint32_t s = 0; s < t.num_states; ++s) ASSERT_LT(ArgmaxAction(t, s), t.num_actions);
  }
  RecordProperty("accepted", accepted);
}

}  // namespace
}  // namespace felis::fw
