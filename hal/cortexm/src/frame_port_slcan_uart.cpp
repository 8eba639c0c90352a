// SPDX-License-Identifier: MIT
// The processor-in-the-loop frame port of the MPS2 boards under QEMU: CAN frames as slcan
// lines (hal/canbus/slcan.hpp) over UART1, the CMSDK APB UART at 0x40005000 (ARM DDI 0479C
// section 4.3; RX interrupt IRQ 2). UART0 stays the text console. QEMU 7.2 models no CAN
// controller on any Cortex-M machine, so `felis pil` connects this UART (qemu's second
// -serial) to the Bullet plant, which speaks the same frames as on a real bus. Everything
// above this file (the CAN board, the flight loop, the controller) is the object code a real
// board runs; this port only carries the frames.
//
// RX: the UART holds one byte and QEMU passes it the next one only after the guest has read
// it, so the RX interrupt moves each byte into a ring at once and the core sleeps (WFI) while
// it waits. When the ring is full the handler leaves the byte in the UART and masks its
// interrupt: QEMU then holds the rest of the stream back (nothing is lost) until Receive()
// has made room and unmasks it. Lines are decoded in thread mode; a malformed one is counted
// and dropped (slcan::LineDecoder).
// TX: whole lines, polled: QEMU's UART hands each written byte to its chardev at once, so a
// line costs no waiting. (At a real 115200 baud a line would take 2 ms: this port is a
// simulator link, not a way to put a board on a bus.)
// Clock: lockstep. The simulator owns the time (its SYNC frames); NowUs, the SysTick time
// base, only bounds the waits.
#include <cstdint>

#include "felis/hal/canbus/slcan.hpp"
#include "felis/hal/cortexm/board.hpp"
#include "felis/hal/cortexm/frame_port.hpp"
#include "felis/hal/cortexm/systick.hpp"

// `felis pil` boots an image on the QEMU machine it names here, in a section no loader maps.
// clang-format off
asm(".pushsection .felis.qemu_machine,\"\",%progbits\n"
    ".asciz \"" FELIS_QEMU_MACHINE "\"\n"
    ".popsection\n");
// clang-format on

extern "C" void UARTRX1_Handler();

namespace felis::hal::cortexm {
namespace {

constexpr uintptr_t kUart1Base = 0x40005000u;
constexpr uint32_t kUart1RxIrq = 2;
constexpr uint32_t kBaudRate = 115200u;
constexpr uint32_t kStateTxFull = 1u << 0;
constexpr uint32_t kStateRxFull = 1u << 1;
constexpr uint32_t kCtrlTxEnable = 1u << 0;
constexpr uint32_t kCtrlRxEnable = 1u << 1;
constexpr uint32_t kCtrlRxIntEnable = 1u << 3;
constexpr uint32_t kIntRx = 1u << 1;
constexpr uintptr_t kNvicIser0 = 0xE000E100u;  // set-enable
constexpr uintptr_t kNvicIcer0 = 0xE000E180u;  // clear-enable
constexpr uintptr_t kNvicIspr0 = 0xE000E200u;  // set-pending
// A lockstep step brings about 100 bytes (IMU, two replies, SYNC); the controller drains them
// every tick, so the ring only has to hold a few steps' worth.
constexpr uint32_t kRxRingBytes = 512;
static_assert((kRxRingBytes & (kRxRingBytes - 1)) == 0, "ring indices wrap by masking");
// A stream of bytes that never completes a line must not stop a wait from ending.
constexpr uint32_t kBytesPerClockRead = 32;

volatile uint32_t& Reg(uintptr_t address) {
  return *reinterpret_cast<volatile uint32_t*>(address);
}
volatile uint32_t& UartData() {
  return Reg(kUart1Base + 0x00);
}
volatile uint32_t& UartState() {
  return Reg(kUart1Base + 0x04);
}
volatile uint32_t& UartCtrl() {
  return Reg(kUart1Base + 0x08);
}
volatile uint32_t& UartIntClear() {
  return Reg(kUart1Base + 0x0C);
}
volatile uint32_t& UartBaudDiv() {
  return Reg(kUart1Base + 0x10);
}

// Single producer (the RX interrupt) / single consumer (thread mode): each index is written by
// one side only, and a byte is stored before the head that publishes it.
volatile uint8_t g_rx_ring[kRxRingBytes];
volatile uint32_t g_rx_head = 0;  // written by the interrupt
volatile uint32_t g_rx_tail = 0;  // written by thread mode
volatile bool g_rx_held = false;  // the interrupt masked itself: the ring was full

void MemoryBarrier() {
  asm volatile("" ::: "memory");
}

class SlcanUartPort final : public canbus::FramePort {
 public:
  void Open() {
    UartBaudDiv() = CoreClockHz() / kBaudRate;  // CMSDK: divider >= 16
    UartCtrl() = kCtrlTxEnable | kCtrlRxEnable | kCtrlRxIntEnable;
    Reg(kNvicIser0) = 1u << kUart1RxIrq;
  }

  bool Send(const can::Frame& frame) override {
    char line[canbus::slcan::kMaxLineBytes];
    const size_t n = canbus::slcan::EncodeLine(frame, line, sizeof line);
    if (n == 0) return false;
    for (size_t i = 0; i < n; ++i) {
      while ((UartState() & kStateTxFull) != 0u) {
      }
      UartData() = static_cast<uint8_t>(line[i]);
    }
    return true;
  }

  bool Receive(can::Frame* frame, uint32_t wait_us) override {
    if (DecodeBuffered(frame)) return true;
    if (wait_us == 0) return false;
    // The clock is read on wake-ups that brought no byte (SysTick's, every 1 ms) and every
    // kBytesPerClockRead wake-ups otherwise: NowUs() costs a 64-bit division, more than the
    // RX interrupt and the decoding of a byte together, and a step brings ~100 bytes.
    const uint32_t start_us = NowUs();
    for (uint32_t wakes = 0;; ++wakes) {
      asm volatile("cpsid i" ::: "memory");
      const bool empty = g_rx_head == g_rx_tail;
      // Sleep until the next byte (or the next SysTick, which bounds the wait). Interrupts are
      // masked around the check, so a byte that lands between it and WFI still wakes the
      // core (a pending interrupt ends WFI even while PRIMASK holds it off).
      if (empty) asm volatile("wfi");
      asm volatile("cpsie i" ::: "memory");
      const bool got_bytes = g_rx_head != g_rx_tail;
      if (DecodeBuffered(frame)) return true;
      if ((!got_bytes || wakes % kBytesPerClockRead == 0) && NowUs() - start_us >= wait_us) {
        return false;
      }
    }
  }

  uint32_t NowUs() override { return static_cast<uint32_t>(SysTickTimeBase::NowUs()); }

 private:
  // Feeds the buffered bytes to the line decoder until one completes a frame.
  bool DecodeBuffered(can::Frame* frame) {
    bool got = false;
    uint32_t tail = g_rx_tail;
    while (!got && tail != g_rx_head) {
      MemoryBarrier();
      got = decoder_.Push(g_rx_ring[tail & (kRxRingBytes - 1)], frame);
      ++tail;
    }
    g_rx_tail = tail;
    if (g_rx_held) {
      // The handler left a byte in the UART: let it run again now that there is room (the
      // byte's interrupt was already taken, so pend it by hand).
      g_rx_held = false;
      Reg(kNvicIspr0) = 1u << kUart1RxIrq;
      Reg(kNvicIser0) = 1u << kUart1RxIrq;
    }
    return got;
  }

  canbus::slcan::LineDecoder decoder_;
};

SlcanUartPort g_port;
bool g_open = false;

}  // namespace

canbus::FramePort* BoardFramePort() {
  if (!g_open) {
    g_port.Open();
    g_open = true;
  }
  return &g_port;
}

FlightClock BoardFlightClock() {
  return FlightClock::kLockstep;
}

}  // namespace felis::hal::cortexm

extern "C" void UARTRX1_Handler() {
  using namespace felis::hal::cortexm;
  // Clear first: a byte that arrives while the loop below runs raises the interrupt again.
  UartIntClear() = kIntRx;
  while ((UartState() & kStateRxFull) != 0u) {
    const uint32_t head = g_rx_head;
    if (head - g_rx_tail == kRxRingBytes) {
      g_rx_held = true;  // full: leave the byte in the UART, QEMU holds back the rest
      Reg(kNvicIcer0) = 1u << kUart1RxIrq;
      return;
    }
    g_rx_ring[head & (kRxRingBytes - 1)] = static_cast<uint8_t>(UartData());
    MemoryBarrier();
    g_rx_head = head + 1;
  }
}
