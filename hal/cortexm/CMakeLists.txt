# SPDX-License-Identifier: MIT
# Board support for the Cortex-M builds (FELIS_TARGET=cortexm, board from the toolchain file).
# Object libraries, so startup, vectors and the console backend always link whole and in any
# order (the fault handler and the UART console refer to each other's halves).
include(${FELIS_TOOLCHAIN_DIR}/felis_image.cmake)

# The board file and the CAN frame port driver come from the board table
# (toolchain/boards/<board>.cmake).
add_library(felis_cortexm OBJECT
  src/startup.cpp
  src/vectors.cpp
  src/${FELIS_BOARD_SOURCE}
  src/systick.cpp
  src/semihosting.cpp
  src/console_format.cpp
  src/${FELIS_BOARD_FRAME_PORT})
target_include_directories(felis_cortexm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(felis_cortexm PRIVATE FELIS_BOARD_NAME="${FELIS_BOARD}"
                           FELIS_BOARD_HAS_FPU=${FELIS_BOARD_HAS_FPU}
                           FELIS_QEMU_MACHINE="${FELIS_QEMU_MACHINE}")
# felis_hal_canbus: the frame port seam and the portable CAN board above it.
target_link_libraries(felis_cortexm PUBLIC felis_hal felis_hal_canbus felis_can_codec
                      PRIVATE felis_warnings)

foreach(console semihost uart)
  add_library(felis_cortexm_console_${console} OBJECT src/console_${console}.cpp)
  target_link_libraries(felis_cortexm_console_${console} PUBLIC felis_cortexm
                        PRIVATE felis_warnings)
endforeach()

# ---- The firmware images ---------------------------------------------------------------------
# felis-fw.elf flies: the flight loop (hal/canbus) on the board's frame port with the policy
# embedded in flash. felis-fw-selftest.elf runs the controller self-test on the same policy and
# exits with its status (a boot check that needs no bus).
# The policy: -DFELIS_DEFAULT_POLICY=<table file> (either form, config/policies/README.md), by
# default the committed extended policy in its deployable form (6.5 KB: one action per state),
# converted by toolchain/embed_blob.py.
set(FELIS_DEFAULT_POLICY "${CMAKE_SOURCE_DIR}/config/policies/extended.fpol"
    CACHE FILEPATH "Policy table file embedded in the Cortex-M images")
if(NOT EXISTS ${FELIS_DEFAULT_POLICY})
  message(FATAL_ERROR "FELIS_DEFAULT_POLICY: no file ${FELIS_DEFAULT_POLICY}")
endif()
# The table's path, for whoever compares the image's flight with `felis drop --policy` (the
# processor-in-the-loop tests, tests/pil).
file(GENERATE OUTPUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/felis-fw.policy.txt
     CONTENT "${FELIS_DEFAULT_POLICY}\n")
set(policy_src ${CMAKE_CURRENT_BINARY_DIR}/gen/default_policy.cpp)
message(STATUS "Cortex-M images: embedding the policy table ${FELIS_DEFAULT_POLICY}")
add_custom_command(OUTPUT ${policy_src}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gen
  COMMAND ${Python3_EXECUTABLE} ${FELIS_TOOLCHAIN_DIR}/embed_blob.py ${FELIS_DEFAULT_POLICY}
          ${policy_src} felis::hal::cortexm kDefaultPolicy
  DEPENDS ${FELIS_DEFAULT_POLICY} ${FELIS_TOOLCHAIN_DIR}/embed_blob.py
  COMMENT "Embedding the policy table into flash"
  VERBATIM)
add_library(felis_cortexm_policy OBJECT ${policy_src})

felis_add_image(felis-fw CONSOLE uart REPORT_ALWAYS BUDGET
  SOURCES app/flight_main.cpp $<TARGET_OBJECTS:felis_cortexm_policy>
  LIBS felis_hal_canbus felis_can_codec felis_firmware)
target_include_directories(felis-fw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)

felis_add_image(felis-fw-selftest CONSOLE uart REPORT_ALWAYS BUDGET
  SOURCES app/self_test_main.cpp app/self_test.cpp $<TARGET_OBJECTS:felis_cortexm_policy>
  LIBS felis_firmware)
target_include_directories(felis-fw-selftest PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
# The self-test image must boot, accept its table and pass its self-test.
add_test(NAME target.felis_fw_selftest COMMAND felis-fw-selftest)
