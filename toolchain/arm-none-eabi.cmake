# SPDX-License-Identifier: MIT
# CMake toolchain for the felis Cortex-M builds (arm-none-eabi-gcc + newlib-nano, bare metal).
# Do not use directly: include it from a board file (cortex-m4.cmake, cortex-m3.cmake) that sets
# FELIS_BOARD first. CMake reads this file several times (once per try_compile), so it only sets
# variables. Board table:
#   mps2-an386  Cortex-M4F, hard float (FPU enabled by the startup, used by board code only)
#   mps2-an385  Cortex-M3, no FPU, soft-float ABI (the build gate forbids __aeabi_f*/__aeabi_d*)
# Both boards run under qemu-system-arm with semihosting, through toolchain/qemu-run.sh, which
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

if(FELIS_BOARD STREQUAL "mps2-an386")
  set(FELIS_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
  set(FELIS_BOARD_HAS_FPU 1)
  set(FELIS_QEMU_MACHINE mps2-an386)
elseif(FELIS_BOARD STREQUAL "mps2-an385")
  set(FELIS_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
  set(FELIS_BOARD_HAS_FPU 0)
  set(FELIS_QEMU_MACHINE mps2-an385)
else()
  message(FATAL_ERROR "unknown FELIS_BOARD '${FELIS_BOARD}' (mps2-an386 or mps2-an385)")
endif()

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
set(FELIS_BOARD "${FELIS_BOARD}" CACHE STRING "Cortex-M board (mps2-an386 or mps2-an385)" FORCE)
set(FELIS_TOOLCHAIN_DIR "${CMAKE_CURRENT_LIST_DIR}")
set(CMAKE_CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_LIST_DIR}/qemu-run.sh;--machine;${FELIS_QEMU_MACHINE}")
