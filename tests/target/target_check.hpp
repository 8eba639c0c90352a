// SPDX-License-Identifier: MIT
// Minimal assertion helper for target tests (no GoogleTest on the target): every failed
// expectation prints one line over the console; Finish() returns the exit status (0 = all
// passed, 1 = some failed) that main() returns and qemu-run.sh hands to ctest.
#pragma once

#include <cstdint>

#include "felis/hal/cortexm/console.hpp"

namespace felis::target {

class Checker {
 public:
  explicit Checker(const char* suite) : suite_(suite) {}

  bool Expect(bool ok, const char* what) {
    ++checks_;
    if (!ok) {
      ++failures_;
      hal::cortexm::ConsoleWrite(suite_);
      hal::cortexm::ConsoleWrite(": FAILED: ");
      hal::cortexm::ConsoleWriteLine(what);
    }
    return ok;
  }

  bool ExpectEq(int64_t actual, int64_t expected, const char* what) {
    const bool ok = Expect(actual == expected, what);
    if (!ok) {
      hal::cortexm::ConsoleWrite("  actual ");
      hal::cortexm::ConsoleWriteInt(actual);
      hal::cortexm::ConsoleWrite(", expected ");
      hal::cortexm::ConsoleWriteInt(expected);
      hal::cortexm::ConsoleWrite("\n");
    }
    return ok;
  }

  uint32_t failures() const { return failures_; }

  int Finish() const {
    hal::cortexm::ConsoleWrite(suite_);
    hal::cortexm::ConsoleWrite(failures_ == 0u ? ": all " : ": FAILED ");
    hal::cortexm::ConsoleWriteInt(failures_ == 0u ? checks_ : failures_);
    hal::cortexm::ConsoleWrite(failures_ == 0u ? " checks passed\n" : " checks\n");
    return failures_ == 0u ? 0 : 1;
  }

 private:
  const char* suite_;
  uint32_t checks_ = 0;
  uint32_t failures_ = 0;
};

}  // namespace felis::target
