// SPDX-License-Identifier: MIT
// Semihosting operations (Arm "Semihosting for AArch32 and AArch64", v2.0): r0 = operation,
// r1 = pointer to the argument block, trap with BKPT 0xAB in Thumb state, result in r0.
#include "felis/hal/cortexm/semihosting.hpp"

#include <cstring>

namespace felis::hal::cortexm::semihost {
namespace {

constexpr int kSysOpen = 0x01;
constexpr int kSysClose = 0x02;
constexpr int kSysWrite0 = 0x04;
constexpr int kSysRead = 0x06;
constexpr int kSysGetCmdline = 0x15;
constexpr int kSysExitExtended = 0x20;
constexpr uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr uint32_t kOpenModeRb = 1;  // fopen mode index of "rb"

int Call(int op, const void* arg) {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void Write0(const char* text) {
  Call(kSysWrite0, text);
}

void Exit(int status) {
  const uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<uint32_t>(status)};
  Call(kSysExitExtended, block);
  for (;;) {
    asm volatile("wfi");
  }
}

bool GetCmdline(char* buf, std::size_t size) {
  uint32_t block[2] = {reinterpret_cast<uint32_t>(buf), static_cast<uint32_t>(size)};
  if (size == 0 || Call(kSysGetCmdline, block) != 0) return false;
  buf[size - 1] = '\0';
  return true;
}

int OpenRead(const char* path) {
  const uint32_t block[3] = {reinterpret_cast<uint32_t>(path), kOpenModeRb,
                             static_cast<uint32_t>(std::strlen(path))};
  return Call(kSysOpen, block);
}

int Read(int handle, void* buf, std::size_t size) {
  const uint32_t block[3] = {static_cast<uint32_t>(handle), reinterpret_cast<uint32_t>(buf),
                             static_cast<uint32_t>(size)};
  const int not_read = Call(kSysRead, block);  // returns the bytes NOT read
  if (not_read < 0 || static_cast<std::size_t>(not_read) > size) return -1;
  return static_cast<int>(size - static_cast<std::size_t>(not_read));
}

void Close(int handle) {
  const uint32_t block[1] = {static_cast<uint32_t>(handle)};
  Call(kSysClose, block);
}

}  // namespace felis::hal::cortexm::semihost
