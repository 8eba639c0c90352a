# SPDX-License-Identifier: MIT
# ARM MPS2 AN385 (Cortex-M3, 25 MHz, no FPU) under qemu-system-arm. Soft-float ABI: the build
# gate forbids every __aeabi_f*/__aeabi_d* helper, so no floating point creeps in.
set(FELIS_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
set(FELIS_BOARD_HAS_FPU 0)
set(FELIS_QEMU_MACHINE mps2-an385)
set(FELIS_BOARD_SOURCE board_mps2.cpp)
# No CAN controller under QEMU: the frames go as slcan lines over UART1 (qemu's second -serial)
# to the simulator, which owns the clock (felis pil).
set(FELIS_BOARD_FRAME_PORT frame_port_slcan_uart.cpp)
