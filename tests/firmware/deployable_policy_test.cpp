// SPDX-License-Identifier: MIT
// The committed deployable policies (config/policies/*.fpol) against the Q-value tables they
// were exported from: the firmware's ArgmaxAction agrees at every state index, the files are
// exactly what WriteActionTable writes today, and a flipped bit in any byte is refused.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include "felis/fw/qtable.hpp"

namespace felis::fw {
namespace {

std::vector<uint8_t> ReadPolicy(const std::string& name) {
  const std::string path = std::string(FELIS_POLICIES_DIR) + "/" + name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path << ": cannot open";
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Committed {
  const char* name;
  uint32_t num_states;
  size_t deployable_bytes;  // header + one byte per state + CRC
  bool every_bit;           // all 8 flips of each byte, else one (bit i % 8 of byte i)
};

// The case's name in test listings (gtest would print the struct's bytes, pointer included).
void PrintTo(const Committed& c, std::ostream* os) {
  *os << c.name;
}

class CommittedDeployablePolicy : public ::testing::TestWithParam<Committed> {};

TEST_P(CommittedDeployablePolicy, ArgmaxEqualsTheQValueTableAtEveryState) {
  const Committed& c = GetParam();
  const auto qbytes = ReadPolicy(std::string(c.name) + ".qtab");
  const auto dbytes = ReadPolicy(std::string(c.name) + ".fpol");
  QTable q, d;
  ASSERT_EQ(ParseQTable(qbytes.data(), qbytes.size(), &q), QTableError::kOk);
  ASSERT_EQ(ParseQTable(dbytes.data(), dbytes.size(), &d), QTableError::kOk);
  EXPECT_NE(q.value_type, kValueAction);
  EXPECT_EQ(d.value_type, kValueAction);
  EXPECT_EQ(dbytes.size(), c.deployable_bytes);
  ASSERT_EQ(q.num_states, c.num_states);
  ASSERT_EQ(d.num_states, q.num_states);
  ASSERT_EQ(d.num_actions, q.num_actions);
  for (uint32_t s = 0; s < q.num_states; ++s) {
    ASSERT_EQ(ArgmaxAction(d, s), ArgmaxAction(q, s)) << c.name << " state " << s;
  }
  for (uint16_t a = 0; a < q.num_actions; ++a) {
    for (int servo = 0; servo < kNumServos; ++servo) {
      ASSERT_EQ(ActionTarget(d, a, servo), ActionTarget(q, a, servo));
    }
  }
}

TEST_P(CommittedDeployablePolicy, IsWhatTheWriterWritesToday) {
  const Committed& c = GetParam();
  const auto qbytes = ReadPolicy(std::string(c.name) + ".qtab");
  QTable q;
  ASSERT_EQ(ParseQTable(qbytes.data(), qbytes.size(), &q), QTableError::kOk);
  std::vector<uint8_t> written(ActionTableBytes(q));
  ASSERT_EQ(WriteActionTable(q, written.data(), written.size()), written.size());
  EXPECT_TRUE(written == ReadPolicy(std::string(c.name) + ".fpol"))
      << c.name << ".fpol is stale: regenerate it (config/policies/README.md)";
}

// Every byte of the file flipped (each parse runs the CRC over the whole file: all 8 bits of
// every byte of the 6.5 KB extended file take seconds under the sanitizers, so there one bit
// per byte, every bit position in turn).
TEST_P(CommittedDeployablePolicy, EveryByteCorruptedIsRefused) {
  const Committed& c = GetParam();
  auto bytes = ReadPolicy(std::string(c.name) + ".fpol");
  QTable t;
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = c.every_bit ? 0 : static_cast<int>(i % 8); bit < 8; bit += c.every_bit ? 1 : 8) {
      bytes[i] ^= static_cast<uint8_t>(1u << bit);
      ASSERT_NE(ParseQTable(bytes.data(), bytes.size(), &t), QTableError::kOk)
          << "byte " << i << " bit " << bit;
      bytes[i] ^= static_cast<uint8_t>(1u << bit);
    }
  }
  EXPECT_EQ(ParseQTable(bytes.data(), bytes.size(), &t), QTableError::kOk);
}

// Header 24 + 12 * dims + 4 * 2 servos * 5 levels: paper 2 dims, extended 5.
INSTANTIATE_TEST_SUITE_P(Committed, CommittedDeployablePolicy,
                         ::testing::Values(Committed{"paper", 1024, 88 + 1024 + 4, true},
                                           Committed{"extended", 6400, 124 + 6400 + 4, false}),
                         [](const ::testing::TestParamInfo<Committed>& p) {
                           return std::string(p.param.name);
                         });

}  // namespace
}  // namespace felis::fw
