// SPDX-License-Identifier: MIT
// Compile-time guarantees of the firmware core: built without exceptions and RTTI (what
// the Cortex-M image runs), and with the integer widths the fixed-point code assumes.
#include <cstdint>

#include "felis/fw/io.hpp"

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "the firmware core must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "the firmware core must be compiled with -fno-rtti"
#endif

static_assert((-1 >> 1) == -1, "arithmetic right shift of negative values (GCC, Clang)");
static_assert(sizeof(felis::fw::Q16) == 4 && sizeof(felis::fw::BinaryAngle) == 4,
              "fixed-point types are exactly their raw word");
