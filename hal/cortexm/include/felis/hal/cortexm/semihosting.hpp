// SPDX-License-Identifier: MIT
// ARM semihosting (ARM DUI 0471, "Semihosting operations"; Arm semihosting spec v2): the
// debugger/QEMU services a BKPT 0xAB trap. Used by target tests for the console, exit status,
// the command line and host file reads (golden vectors). All calls block; none allocates.
// Only valid with a debugger or qemu -semihosting attached: on a bare board it hard-faults.
#pragma once

#include <cstddef>
#include <cstdint>

namespace felis::hal::cortexm::semihost {

// Writes a NUL-terminated string to the host console.
void Write0(const char* text);

// Ends the program with a status code (SYS_EXIT_EXTENDED, ADP_Stopped_ApplicationExit):
// qemu-system-arm exits with this status.
[[noreturn]] void Exit(int status);

// Copies the command line ("prog arg1 arg2 ...", qemu's -semihosting-config arg=...) into buf
// (NUL-terminated). Returns false if it does not fit or the host refuses.
bool GetCmdline(char* buf, std::size_t size);

// Opens a host file for binary reading; returns a handle >= 0 or -1.
int OpenRead(const char* path);
// Reads up to size bytes; returns the number read (0 at end of file) or -1 on error.
int Read(int handle, void* buf, std::size_t size);
void Close(int handle);

}  // namespace felis::hal::cortexm::semihost
