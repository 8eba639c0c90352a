// SPDX-License-Identifier: MIT
// Console backend for the firmware image: UART0 of the MPS2 boards, an ARM CMSDK APB UART
// (ARM DDI 0479C, "Cortex-M System Design Kit", section 4.3) at 0x40004000, 115200 baud.
// Polled transmit; QEMU connects it to qemu-run.sh's stdout.
#include <cstdint>

#include "felis/hal/cortexm/board.hpp"
#include "felis/hal/cortexm/console.hpp"

namespace felis::hal::cortexm {
namespace {

constexpr uintptr_t kUart0Base = 0x40004000u;
constexpr uint32_t kBaudRate = 115200u;
constexpr uint32_t kStateTxFull = 1u << 0;
constexpr uint32_t kCtrlTxEnable = 1u << 0;

volatile uint32_t& Reg(uintptr_t offset) {
  return *reinterpret_cast<volatile uint32_t*>(kUart0Base + offset);
}
volatile uint32_t& Data() {
  return Reg(0x00);
}
volatile uint32_t& State() {
  return Reg(0x04);
}
volatile uint32_t& Ctrl() {
  return Reg(0x08);
}
volatile uint32_t& BaudDiv() {
  return Reg(0x10);
}

}  // namespace

void ConsoleInit() {
  BaudDiv() = CoreClockHz() / kBaudRate;  // CMSDK: divider >= 16
  Ctrl() = kCtrlTxEnable;
}

void ConsoleWrite(const char* text) {
  for (; *text != '\0'; ++text) {
    if (*text == '\n') {
      while ((State() & kStateTxFull) != 0u) {
      }
      Data() = '\r';
    }
    while ((State() & kStateTxFull) != 0u) {
    }
    Data() = static_cast<uint8_t>(*text);
  }
}

}  // namespace felis::hal::cortexm
