// SPDX-License-Identifier: MIT
// Console backend for target tests: semihosting SYS_WRITE0 (appears on qemu's stdout).
#include "felis/hal/cortexm/console.hpp"
#include "felis/hal/cortexm/semihosting.hpp"

namespace felis::hal::cortexm {

void ConsoleInit() {}

void ConsoleWrite(const char* text) {
  semihost::Write0(text);
}

}  // namespace felis::hal::cortexm
