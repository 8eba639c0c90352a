// SPDX-License-Identifier: MIT
// Whole-string integer parsing for command-line values: "12" parses, "12x", "" and overflow do not.
#pragma once

#include <stdexcept>
#include <string>

namespace felis::tools {

// True and *out set when all of `text` is a decimal integer that fits a long.
inline bool ParseWholeLong(const std::string& text, long* out) {
  size_t used = 0;
  try {
    *out = std::stol(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used != 0 && used == text.size();
}

}  // namespace felis::tools
