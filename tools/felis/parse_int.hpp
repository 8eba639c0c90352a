// SPDX-License-Identifier: MIT
// Whole-string integer parsing for command-line values: "12" parses, "12x", "" and overflow do not.
#pragma once

#include <stdexcept>
#include <string>

namespace felis::tools {

// True and *out set when all of `text` is a decimal integer that fits a long.
inline bool ParseWholeLong(const std::string& text, long* out) {
  // std::stol would also take leading blanks and a '+'.
  if (text.empty() || !(text[0] == '-' || (text[0] >= '0' && text[0] <= '9'))) return false;
  size_t used = 0;
  try {
    *out = std::stol(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used != 0 && used == text.size();
}

}  // namespace felis::tools
