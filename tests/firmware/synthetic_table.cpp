// SPDX-License-Identifier: MIT
#include "synthetic_table.hpp"

#include <stdexcept>

#include "felis/fw/robot_constants.hpp"

namespace felis::test {
namespace {

fw::QTableSpec PaperSpec(uint8_t value_type) {
  fw::QTableSpec spec;
  spec.space = fw::PaperStateSpace();
  spec.value_type = value_type;
  spec.num_levels = fw::robot::kNumActionLevels;
  for (int s = 0; s < fw::kNumServos; ++s) {
    for (int l = 0; l < spec.num_levels; ++l) spec.levels_ba[s][l] = fw::robot::kActionLevelsBa[l];
  }
  spec.scale_q16 = 1 << 10;
  return spec;
}

std::vector<uint8_t> Write(const fw::QTableSpec& spec, const std::vector<int16_t>& v) {
  std::vector<uint8_t> out(fw::QTableBytes(spec));
  if (fw::WriteQTable(spec, v.data(), v.size(), out.data(), out.size()) != out.size()) {
    throw std::runtime_error("synthetic table: writer refused the spec");
  }
  return out;
}

}  // namespace

std::vector<uint8_t> SyntheticPaperTable(uint32_t seed, uint8_t value_type) {
  const fw::QTableSpec spec = PaperSpec(value_type);
  const size_t n = size_t{fw::NumStates(spec.space)} * 25;
  std::vector<int16_t> v(n);
  uint32_t x = seed * 2654435761u + 12345u;
  for (size_t i = 0; i < n; ++i) {
    x ^= x << 13;  // xorshift32 (Marsaglia 2003): fixed, portable sequence
    x ^= x >> 17;
    x ^= x << 5;
    v[i] = static_cast<int16_t>(static_cast<int32_t>(x % 255) - 127);
  }
  return Write(spec, v);
}

std::vector<uint8_t> ConstantPaperTable(uint16_t action) {
  const fw::QTableSpec spec = PaperSpec(fw::kValueInt8);
  const size_t n = size_t{fw::NumStates(spec.space)} * 25;
  std::vector<int16_t> v(n, 0);
  for (size_t s = 0; s < n / 25; ++s) v[s * 25 + action] = 1;
  return Write(spec, v);
}

}  // namespace felis::test
