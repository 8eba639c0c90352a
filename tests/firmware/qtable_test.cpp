// SPDX-License-Identifier: MIT
// The Q-table format: round trip, every single-byte corruption rejected, wrong dimensions
// rejected, argmax ties, CRC check value; the same for the deployable (action-index) form.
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

// ---- The deployable form (value type 3: one action index per state) ----------------------

std::vector<uint8_t> Deployable(const std::vector<uint8_t>& qtable) {
  QTable src;
  EXPECT_EQ(ParseQTable(qtable.data(), qtable.size(), &src), QTableError::kOk);
  std::vector<uint8_t> out(ActionTableBytes(src));
  EXPECT_EQ(WriteActionTable(src, out.data(), out.size()), out.size());
  return out;
}

TEST(ActionTableTest, KeepsEveryStatesArgmaxHeaderAndLevels) {
  for (const uint8_t type : {kValueInt16, kValueInt8}) {
    const QTableSpec spec = SmallSpec(type);
    auto values = Values(8 * 9, type == kValueInt8);
    // A tie at the row's maximum: the lower action, 2, is the argmax.
    const int16_t top = type == kValueInt8 ? 127 : 32767;
    values[5 * 9 + 2] = values[5 * 9 + 6] = top;
    const auto qtable = Write(spec, values);
    const auto bytes = Deployable(qtable);
    EXPECT_EQ(bytes.size(), 24 + 2 * 12 + 4 * 2 * 3 + 8 + 4u);
    QTable q, t;
    ASSERT_EQ(ParseQTable(qtable.data(), qtable.size(), &q), QTableError::kOk);
    ASSERT_EQ(ParseQTable(bytes.data(), bytes.size(), &t), QTableError::kOk);
    EXPECT_EQ(t.value_type, kValueAction);
    EXPECT_EQ(t.scale_q16, kActionTableScaleQ16);
    EXPECT_EQ(t.num_states, 8u);
    EXPECT_EQ(t.num_actions, 9);
    EXPECT_EQ(t.num_levels, 3);
    // Everything before the values but the value type and scale is the source's, byte for byte.
    for (size_t i = 0; i < 24 + 2 * 12 + 4 * 2 * 3; ++i) {
      if (i == 9 || (i >= 20 && i < 24)) continue;
      EXPECT_EQ(bytes[i], qtable[i]) << "header byte " << i;
    }
    EXPECT_EQ(ArgmaxAction(q, 5), 2);
    for (uint32_t s = 0; s < 8; ++s) {
      EXPECT_EQ(ArgmaxAction(t, s), ArgmaxAction(q, s)) << "state " << s;
      // QValue is defined: 1 for the stored action, 0 for the others (argmax agrees).
      for (uint16_t a = 0; a < 9; ++a) {
        EXPECT_EQ(QValue(t, s, a), a == ArgmaxAction(q, s) ? 1 : 0);
      }
    }
    for (uint16_t a = 0; a < 9; ++a) {
      for (int servo = 0; servo < kNumServos; ++servo) {
        EXPECT_EQ(ActionTarget(t, a, servo), ActionTarget(q, a, servo));
      }
    }
    EXPECT_EQ(ArgmaxAction(t, 8), 0);  // out of range: defined, as for Q values
    // Writing the deployable form of a deployable table gives the same bytes.
    EXPECT_EQ(Deployable(bytes), bytes);
  }
}

TEST(ActionTableTest, WritersRefuseBadInput) {
  const auto qtable = Write(SmallSpec(kValueInt16), Values(72, false));
  QTable src;
  ASSERT_EQ(ParseQTable(qtable.data(), qtable.size(), &src), QTableError::kOk);
  std::vector<uint8_t> out(ActionTableBytes(src));
  EXPECT_EQ(WriteActionTable(src, out.data(), out.size() - 1), 0u);
  EXPECT_EQ(WriteActionTable(src, nullptr, out.size()), 0u);
  const QTable unparsed;
  EXPECT_EQ(ActionTableBytes(unparsed), 0u);
  EXPECT_EQ(WriteActionTable(unparsed, out.data(), out.size()), 0u);
  // WriteQTable writes Q values only: an action table comes from a parsed one.
  QTableSpec spec = SmallSpec(kValueInt16);
  spec.value_type = kValueAction;
  EXPECT_EQ(QTableBytes(spec), 0u);
  const auto values = Values(72, true);
  EXPECT_EQ(WriteQTable(spec, values.data(), values.size(), out.data(), out.size()), 0u);
  EXPECT_EQ(StateValueBytes(kValueInt8, 25), 25u);
  EXPECT_EQ(StateValueBytes(kValueInt16, 25), 50u);
  EXPECT_EQ(StateValueBytes(kValueAction, 25), 1u);
  EXPECT_EQ(StateValueBytes(4, 25), 0u);
}

TEST(ActionTableTest, EverySingleByteCorruptionIsRejected) {
  const auto good = Deployable(Write(SmallSpec(kValueInt16), Values(72, false)));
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
  EXPECT_NE(ParseQTable(good.data(), good.size() - 1, &t), QTableError::kOk);
  auto longer = good;
  longer.push_back(0);
  EXPECT_NE(ParseQTable(longer.data(), longer.size(), &t), QTableError::kOk);
}

TEST(ActionTableTest, OutOfRangeActionIsRejectedEvenWithAValidCrc) {
  const auto good = Deployable(Write(SmallSpec(kValueInt16), Values(72, false)));
  const size_t values = 24 + 2 * 12 + 4 * 2 * 3;
  QTable t;
  for (const size_t state : {size_t{0}, size_t{3}, size_t{7}}) {
    for (const int action : {9, 10, 255}) {  // 9 actions: 0..8 are valid
      auto b = good;
      b[values + state] = static_cast<uint8_t>(action);
      Reseal(&b);
      EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadAction)
          << "state " << state << " action " << action;
      EXPECT_EQ(t.num_states, 0u);
    }
    auto b = good;
    b[values + state] = 8;  // the last valid action is accepted
    Reseal(&b);
    EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kOk);
    EXPECT_EQ(ArgmaxAction(t, static_cast<uint32_t>(state)), 8);
  }
  auto b = good;
  b[20] = 1;  // scale 1.0 + 2^-16: an action table's scale is fixed
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadField);
  b = good;
  b[9] = kValueInt8;  // the same bytes read as Q values: the size no longer matches
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadSize);
  b = good;
  b[9] = 4;  // an unknown value type
  Reseal(&b);
  EXPECT_EQ(ParseQTable(b.data(), b.size(), &t), QTableError::kBadActions);
}

// The table of tests/target/firmware_core_test.cpp: the same bytes on the host and the target
// (the target test checks the same CRC-32 of its deployable form).
constexpr uint32_t kTargetDeployableCrc = 0x2144DF1Cu;

TEST(ActionTableTest, TargetTestTableHasTheTargetsBytes) {
  QTableSpec spec;
  spec.space.num_dims = 1;
  spec.space.dim[0] = StateDim{Feature::kPsi, true, 4, INT32_MIN, 0x40000000u};
  spec.value_type = kValueInt16;
  spec.num_levels = 5;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < 5; ++l) spec.levels_ba[s][l] = (l - 2) * 0x20000000;
  }
  std::vector<int16_t> v(100);
  for (int i = 0; i < 100; ++i) v[i] = static_cast<int16_t>((i * 37) % 101 - 50);
  v[2 * 25 + 7] = 900;
  v[2 * 25 + 3] = 900;
  const auto bytes = Deployable(Write(spec, v));
  ASSERT_EQ(bytes.size(), 24 + 12 + 4 * 2 * 5 + 4 + 4u);
  const uint8_t want_actions[4] = {19, 5, 3, 15};
  for (int s = 0; s < 4; ++s) EXPECT_EQ(bytes[76 + s], want_actions[s]) << "state " << s;
  EXPECT_EQ(Crc32(bytes.data(), bytes.size()), kTargetDeployableCrc);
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
                       size_t{t.num_states} * StateValueBytes(t.value_type, t.num_actions);
    ASSERT_EQ(end + 4, b.size());
    ASSERT_EQ(NumStates(t.space), t.num_states);
    for (uint32_t s = 0; s < t.num_states; ++s) ASSERT_LT(ArgmaxAction(t, s), t.num_actions);
  }
  RecordProperty("accepted", accepted);
}

}  // namespace
}  // namespace felis::fw
