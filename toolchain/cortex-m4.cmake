# SPDX-License-Identifier: MIT
# Preset cortex-m4: Cortex-M4F on QEMU's ARM MPS2 AN386 board.
set(FELIS_BOARD "mps2-an386")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
