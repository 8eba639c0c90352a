# SPDX-License-Identifier: MIT
# hal/canbus: the portable CAN board (the robot's bus protocol above one FramePort) and the
# flight loop. Built with the firmware's rules (integer-only, no heap, exceptions or RTTI) for
# the host and for every Cortex-M board; hal/socketcan and hal/cortexm provide the ports.
add_library(felis_hal_canbus STATIC src/can_board.cpp src/slcan.cpp src/units.cpp)
target_include_directories(felis_hal_canbus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(felis_hal_canbus PUBLIC felis_can_codec felis_hal felis_firmware
                      PRIVATE felis_warnings)
target_compile_options(felis_hal_canbus PRIVATE -fno-exceptions -fno-rtti)
