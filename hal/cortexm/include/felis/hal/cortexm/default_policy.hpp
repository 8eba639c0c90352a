// SPDX-License-Identifier: MIT
// The policy table embedded in the firmware image's flash at build time (FELIS_DEFAULT_POLICY
// in hal/cortexm/CMakeLists.txt, converted by toolchain/embed_blob.py). Its bytes are a
// Q-table blob (felis/fw/qtable.hpp format); the controller validates it at start.
#pragma once

#include <cstddef>
#include <cstdint>

namespace felis::hal::cortexm {

extern const uint8_t kDefaultPolicy[];
extern const size_t kDefaultPolicyBytes;

}  // namespace felis::hal::cortexm
