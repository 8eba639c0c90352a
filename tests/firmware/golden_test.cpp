// SPDX-License-Identifier: MIT
// Golden vectors: the committed files replay bit for bit through the controller, and the
// generator reproduces them from the committed traces (so trace, tool and file agree).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include "golden_format.hpp"
#include "golden_make.hpp"
#include "synthetic_table.hpp"
#include "trace.hpp"

namespace felis::golden {
namespace {

std::vector<uint8_t> ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  EXPECT_TRUE(f.good()) << path;
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

struct Case {
  const char* golden;
  const char* trace;
};

// gtest prints the case in test listings (and so in ctest's names): the files, not pointers.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.golden << " from " << c.trace;
}

class GoldenTest : public ::testing::TestWithParam<Case> {};

TEST_P(GoldenTest, ReplaysBitForBit) {
  const auto file = ReadFile(test::DataPath(GetParam().golden));
  EXPECT_LT(file.size(), 300u * 1024);
  fw::Controller c(fw::DefaultControllerConfig());
  const ReplayResult r = Replay(file.data(), file.size(), &c);
  ASSERT_TRUE(r.file_ok);
  ASSERT_TRUE(r.table_ok);
  EXPECT_GT(r.records, 1000u);
  EXPECT_EQ(r.first_mismatch, -1);
  EXPECT_EQ(r.mismatches, 0u);
  // The fall went through all three flight phases and the policy acted.
  FileView v;
  ASSERT_TRUE(ParseFile(file.data(), file.size(), &v));
  bool saw[3] = {false, false, false};
  int actions = 0;
  uint8_t last_action = 255;
  for (uint32_t i = 0; i < v.num_records; ++i) {
    const uint8_t* out = v.records + size_t{i} * (kInputBytes + kOutputBytes) + kInputBytes;
    if (out[1] < 3) saw[out[1]] = true;
    if (out[1] == 1 && out[2] != last_action) {
      ++actions;
      last_action = out[2];
    }
  }
  EXPECT_TRUE(saw[0] && saw[1] && saw[2]);
  EXPECT_GE(actions, 3);
}

TEST_P(GoldenTest, GeneratorReproducesTheCommittedFile) {
  const auto rows = test::ReadTrace(test::DataPath(GetParam().trace));
  const auto table = test::SyntheticPaperTable(test::kGoldenSeed, fw::kValueInt8);
  EXPECT_EQ(test::MakeGolden(rows, table), ReadFile(test::DataPath(GetParam().golden)));
}

TEST_P(GoldenTest, DetectsAChangedOutput) {
  auto file = ReadFile(test::DataPath(GetParam().golden));
  FileView v;
  ASSERT_TRUE(ParseFile(file.data(), file.size(), &v));
  // Flip one output bit of record 500 and re-seal: the replay must point at record 500.
  const size_t off = static_cast<size_t>(v.records - file.data()) +
                     500 * (kInputBytes + kOutputBytes) + kInputBytes + 44;
  file[off] ^= 1;
  const uint32_t crc = fw::Crc32(file.data(), file.size() - 4);
  for (int k = 0; k < 4; ++k) file[file.size() - 4 + k] = static_cast<uint8_t>(crc >> (8 * k));
  fw::Controller c(fw::DefaultControllerConfig());
  const ReplayResult r = Replay(file.data(), file.size(), &c);
  EXPECT_EQ(r.first_mismatch, 500);
  EXPECT_EQ(r.mismatches, 1u);
  file[10] ^= 1;  // damaged header / CRC: refused
  EXPECT_FALSE(Replay(file.data(), file.size(), &c).file_ok);
}

std::string CaseName(const ::testing::TestParamInfo<Case>& p) {
  const std::string file = p.param.trace;
  return file.substr(0, file.find('.'));
}

INSTANTIATE_TEST_SUITE_P(Falls, GoldenTest,
                         ::testing::Values(Case{"golden_fall_180.bin", "fall_180.csv"},
                                           Case{"golden_fall_90.bin", "fall_90.csv"}),
                         CaseName);

}  // namespace
}  // namespace felis::golden
