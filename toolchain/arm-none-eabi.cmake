# SPDX-License-Identifier: MIT
# CMake toolchain for the felis Cortex-M builds (arm-none-eabi-gcc + newlib-nano, bare metal).
# Do not use directly: include it from a board file (cortex-m4.cmake, cortex-m3.cmake) that sets
# FELIS_BOARD first. CMake reads this file several times (once per try_compile), so it only sets
# variables. The QEMU boards run under qemu-system-arm with semihosting, through toolchain/qemu-run.sh, which
# ctest prepends to every target test (CMAKE_CROSSCOMPILING_EMULATOR).
if(NOT FELIS_BOARD)
  message(FATAL_ERROR "toolchain/arm-none-eabi.cmake: include it from a board toolchain file")
endif()

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# Compiler checks build a static library: no linker script or startup code needed for them.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

# The board table is the folder toolchain/boards: one file per board, setting FELIS_CPU_FLAGS,
# FELIS_BOARD_HAS_FPU, FELIS_QEMU_MACHINE (empty: no emulator), FELIS_BOARD_SOURCE (the board
# file in hal/cortexm/src) and FELIS_BOARD_FRAME_PORT (its CAN frame port driver). The linker
# script is toolchain/ld/<board>.ld. Adding a board: docs/porting.md.
set(_felis_board_file "${CMAKE_CURRENT_LIST_DIR}/boards/${FELIS_BOARD}.cmake")
if(NOT EXISTS "${_felis_board_file}")
  file(GLOB _felis_boards RELATIVE "${CMAKE_CURRENT_LIST_DIR}/boards" "${CMAKE_CURRENT_LIST_DIR}/boards/*.cmake")
  message(FATAL_ERROR "unknown FELIS_BOARD '${FELIS_BOARD}': no ${_felis_board_file} (boards: ${_felis_boards})")
endif()
include("${_felis_board_file}")

# The firmware is C++17 without exceptions, RTTI or thread-safe statics (no __cxa_guard_*);
# -fstack-usage / -fcallgraph-info feed the max-stack report (toolchain/size_report.py).
set(_felis_common "${FELIS_CPU_FLAGS} -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${_felis_common}")
set(CMAKE_CXX_FLAGS_INIT
    "${_felis_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${FELIS_CPU_FLAGS}")
# newlib-nano for memcpy/memset only. No libnosys and no _sbrk/end symbol: anything that pulls
# in malloc fails the link; the POST_BUILD gate (check_image.sh) catches the rest by symbol.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "--specs=nano.specs -nostartfiles -Wl,--gc-sections -Wl,--no-warn-rwx-segments")

set(FELIS_TARGET "cortexm" CACHE STRING "host or cortexm" FORCE)
set(FELIS_BOARD "${FELIS_BOARD}" CACHE STRING "Cortex-M board (a file in toolchain/boards)" FORCE)
set(FELIS_TOOLCHAIN_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(CMAKE_CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_LIST_DIR}/qemu-run.sh;--machine;${FELIS_QEMU_MACHINE}")
