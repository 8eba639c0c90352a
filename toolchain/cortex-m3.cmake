# SPDX-License-Identifier: MIT
# Preset cortex-m3: FPU-less Cortex-M3 on QEMU's ARM MPS2 AN385 board (soft float ABI).
set(FELIS_BOARD "mps2-an385")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
