// SPDX-License-Identifier: MIT
// Text console of the Cortex-M board. One backend is linked per image (chosen in CMake, never
// by #if): felis_cortexm_console_semihost (target tests: output on the host's stdout through
// semihosting) or felis_cortexm_console_uart (the firmware image: CMSDK UART0, 115200 8N1).
// Blocking, allocation-free, callable from thread mode only (not from interrupts).
#pragma once

#include <cstdint>

namespace felis::hal::cortexm {

// Backend hooks (defined by the linked console library).
void ConsoleInit();
void ConsoleWrite(const char* text);

// Formatting on top of ConsoleWrite (no printf: newlib's allocates).
void ConsoleWriteInt(int64_t value);
void ConsoleWriteHex(uint32_t value);  // 0x%08x
void ConsoleWriteLine(const char* text);

}  // namespace felis::hal::cortexm
