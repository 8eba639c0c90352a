# SPDX-License-Identifier: MIT
# Board support for the Cortex-M builds (FELIS_TARGET=cortexm, board from the toolchain file).
# Object libraries, so startup, vectors and the console backend always link whole and in any
# order (the fault handler and the UART console refer to each other's halves).
include(${FELIS_TOOLCHAIN_DIR}/felis_image.cmake)

add_library(felis_cortexm OBJECT
  src/startup.cpp
  src/vectors.cpp
  src/board_mps2.cpp
  src/systick.cpp
  src/semihosting.cpp
  src/console_format.cpp
  src/can_port_none.cpp)  # the CAN peripheral seam: a real board links its driver instead
target_include_directories(felis_cortexm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(felis_cortexm PRIVATE FELIS_BOARD_NAME="${FELIS_BOARD}"
                           FELIS_BOARD_HAS_FPU=${FELIS_BOARD_HAS_FPU})
target_link_libraries(felis_cortexm PUBLIC felis_hal PRIVATE felis_warnings)

foreach(console semihost uart)
  add_library(felis_cortexm_console_${console} OBJECT src/console_${console}.cpp)
  target_link_libraries(felis_cortexm_console_${console} PUBLIC felis_cortexm
                        PRIVATE felis_warnings)
endforeach()
