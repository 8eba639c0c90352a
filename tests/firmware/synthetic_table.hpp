// SPDX-License-Identifier: MIT
// Test-only: small deterministic Q-tables in the firmware's format (the golden falls' policy
// until trained tables exist).
#ifndef FELIS_TESTS_FIRMWARE_SYNTHETIC_TABLE_HPP_
#define FELIS_TESTS_FIRMWARE_SYNTHETIC_TABLE_HPP_

#include <cstdint>
#include <vector>

#include "felis/fw/qtable.hpp"

namespace felis::test {

// The paper's space and levels (robot_constants.hpp), values from a fixed hash of
// (seed, state, action); int8 keeps the golden file small.
std::vector<uint8_t> SyntheticPaperTable(uint32_t seed, uint8_t value_type);

// Every state's argmax is `action` (the rest 0): a constant policy.
std::vector<uint8_t> ConstantPaperTable(uint16_t action);

}  // namespace felis::test

#endif  // FELIS_TESTS_FIRMWARE_SYNTHETIC_TABLE_HPP_
