// SPDX-License-Identifier: MIT
// Board support entry points shared by every felis Cortex-M image. The reset handler
// (startup.cpp) initialises .data/.bss, paints the stack, calls BoardInit() (clock set-up, FPU
// on the M4F) and then main(); main's return value goes to BoardExit().
#pragma once

#include <cstdint>

namespace felis::hal::cortexm {

// Core clock after BoardInit(), in Hz (the MPS2 FPGA boards run a fixed 25 MHz; a real part
// would program its PLL in BoardInit and report the result here).
uint32_t CoreClockHz();

// Clock set-up and any board peripherals that must be up before main().
void BoardInit();

// Stops the program with a status code: under QEMU/a debugger via semihosting exit, so the
// status is the emulator's exit code. Never returns.
[[noreturn]] void BoardExit(int status);

// Name of the board this image was built for (e.g. "mps2-an386").
const char* BoardName();

// Deepest main-stack use so far, in bytes, measured by the untouched paint pattern the reset
// handler writes over the stack region (a runtime cross-check of the static stack report).
uint32_t StackHighWaterBytes();
uint32_t StackReservedBytes();

}  // namespace felis::hal::cortexm
