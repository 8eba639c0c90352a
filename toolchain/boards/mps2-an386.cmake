# SPDX-License-Identifier: MIT
# ARM MPS2 AN386 (Cortex-M4F, 25 MHz) under qemu-system-arm. Hard float: the FPU is enabled by
# the startup and used by board code only (the firmware core is integer-only).
set(FELIS_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(FELIS_BOARD_HAS_FPU 1)
set(FELIS_QEMU_MACHINE mps2-an386)
set(FELIS_BOARD_SOURCE board_mps2.cpp)
# No CAN controller under QEMU: the frames go as slcan lines over UART1 (qemu's second -serial)
# to the simulator, which owns the clock (felis pil).
set(FELIS_BOARD_FRAME_PORT frame_port_slcan_uart.cpp)
