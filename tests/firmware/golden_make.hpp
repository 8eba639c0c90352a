// SPDX-License-Identifier: MIT
// Test-only: build a golden-vector file (golden_format.hpp) from a plant trace and a table.
#ifndef FELIS_TESTS_FIRMWARE_GOLDEN_MAKE_HPP_
#define FELIS_TESTS_FIRMWARE_GOLDEN_MAKE_HPP_

#include <cstdint>
#include <vector>

#include "trace.hpp"

namespace felis::test {

std::vector<uint8_t> MakeGolden(const std::vector<TraceRow>& rows,
                                const std::vector<uint8_t>& table);

// The table the committed golden files use: SyntheticPaperTable(kGoldenSeed, int8).
inline constexpr uint32_t kGoldenSeed = 1;

}  // namespace felis::test

#endif  // FELIS_TESTS_FIRMWARE_GOLDEN_MAKE_HPP_
