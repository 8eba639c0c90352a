// SPDX-License-Identifier: MIT
// Number formatting for the console (fixed buffers, no printf).
#include "felis/hal/cortexm/console.hpp"

namespace felis::hal::cortexm {

void ConsoleWriteInt(int64_t value) {
  char buf[21];
  int i = 20;
  buf[i] = '\0';
  const bool negative = value < 0;
  // Negate in unsigned arithmetic so INT64_MIN is well defined.
  uint64_t magnitude = negative ? 0u - static_cast<uint64_t>(value) : static_cast<uint64_t>(value);
  do {
    buf[--i] = static_cast<char>('0' + magnitude % 10u);
    magnitude /= 10u;
  } while (magnitude != 0u);
  if (negative) buf[--i] = '-';
  ConsoleWrite(buf + i);
}

void ConsoleWriteHex(uint32_t value) {
  char buf[11] = {'0', 'x'};
  for (int i = 0; i < 8; ++i) {
    const uint32_t nibble = (value >> (28 - 4 * i)) & 0xFu;
    buf[2 + i] = static_cast<char>(nibble < 10u ? '0' + nibble : 'a' + nibble - 10u);
  }
  buf[10] = '\0';
  ConsoleWrite(buf);
}

void ConsoleWriteLine(const char* text) {
  ConsoleWrite(text);
  ConsoleWrite("\n");
}

}  // namespace felis::hal::cortexm
