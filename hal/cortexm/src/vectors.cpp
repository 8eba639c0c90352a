// SPDX-License-Identifier: MIT
// Vector table (ARMv7-M: 16 system entries, then device IRQs; the MPS2 AN385/AN386 FPGA
// images have 32 IRQs). Unused interrupts go to Default_Handler, which reports and exits.
// A driver that takes an interrupt defines its handler; the weak alias stands in otherwise.
#include <cstdint>

extern "C" {
extern uint32_t __stack_top;
void Reset_Handler();
void Fault_Handler();
void SysTick_Handler();
void Default_Handler() {
  Fault_Handler();
}
// IRQ 2: UART1 receive (the slcan frame port, frame_port_slcan_uart.cpp).
void UARTRX1_Handler() __attribute__((weak, alias("Default_Handler")));
}

namespace {
using Vector = void (*)();
constexpr int kIrqCount = 32;
}  // namespace

// clang-format off
extern "C" __attribute__((section(".isr_vector"), used)) const Vector g_vectors[16 + kIrqCount] = {
    reinterpret_cast<Vector>(&__stack_top),
    Reset_Handler,
    Fault_Handler,  // NMI
    Fault_Handler,  // HardFault
    Fault_Handler,  // MemManage
    Fault_Handler,  // BusFault
    Fault_Handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    SysTick_Handler,
    Default_Handler, Default_Handler, UARTRX1_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler,
};
// clang-format on
