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
# felis_can_codec: the frame type of the CAN port seam (firmware/can).
target_link_libraries(felis_cortexm PUBLIC felis_hal felis_can_codec PRIVATE felis_warnings)

foreach(console semihost uart)
  add_library(felis_cortexm_console_${console} OBJECT src/console_${console}.cpp)
  target_link_libraries(felis_cortexm_console_${console} PUBLIC felis_cortexm
                        PRIVATE felis_warnings)
endforeach()

# ---- The firmware image felis-fw.elf -------------------------------------------------------
# The policy table embedded in flash, converted at build time (toolchain/embed_blob.py):
#   1. -DFELIS_DEFAULT_POLICY=<table file> if given (either form), else
#      config/policies/extended.fpol if committed: the extended policy's deployable form (one
#      action per state, 6528 B; its Q-value table, 320 KB, does not fit the 64 KB flash);
#   2. else config/policies/paper.qtab (the trained paper-mode Q-value table, 51 KB);
#   3. else the table of the firmware tests' golden fall (tests/data/golden_fall_180.bin
#      carries the table the host ran it with);
#   4. else a deterministic synthetic table generated from the documented format
#      (toolchain/gen_synthetic_policy.py), so a tree without data still builds.
set(FELIS_DEFAULT_POLICY "" CACHE FILEPATH "policy table embedded in felis-fw.elf (empty: auto)")
set(policy_src ${CMAKE_CURRENT_BINARY_DIR}/gen/default_policy.cpp)
set(policy_golden ${CMAKE_SOURCE_DIR}/tests/data/golden_fall_180.bin)
set(embed_args)
if(NOT FELIS_DEFAULT_POLICY STREQUAL "")
  set(policy_bin ${FELIS_DEFAULT_POLICY})
elseif(EXISTS ${CMAKE_SOURCE_DIR}/config/policies/extended.fpol)
  set(policy_bin ${CMAKE_SOURCE_DIR}/config/policies/extended.fpol)
elseif(EXISTS ${CMAKE_SOURCE_DIR}/config/policies/paper.qtab)
  set(policy_bin ${CMAKE_SOURCE_DIR}/config/policies/paper.qtab)
elseif(EXISTS ${policy_golden})
  set(policy_bin ${policy_golden})
  set(embed_args --from-golden)
else()
  set(policy_bin ${CMAKE_CURRENT_BINARY_DIR}/gen/synthetic_policy.fqtb)
  add_custom_command(OUTPUT ${policy_bin}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gen
    COMMAND ${Python3_EXECUTABLE} ${FELIS_TOOLCHAIN_DIR}/gen_synthetic_policy.py ${policy_bin}
    DEPENDS ${FELIS_TOOLCHAIN_DIR}/gen_synthetic_policy.py
    COMMENT "Generating the synthetic policy table (no committed policy file)"
    VERBATIM)
endif()
message(STATUS "felis-fw: embedding the policy table from ${policy_bin} ${embed_args}")
add_custom_command(OUTPUT ${policy_src}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gen
  COMMAND ${Python3_EXECUTABLE} ${FELIS_TOOLCHAIN_DIR}/embed_blob.py ${embed_args} ${policy_bin}
          ${policy_src} felis::hal::cortexm kDefaultPolicy
  DEPENDS ${policy_bin} ${FELIS_TOOLCHAIN_DIR}/embed_blob.py
  COMMENT "Embedding the policy table into flash"
  VERBATIM)

felis_add_image(felis-fw CONSOLE uart REPORT_ALWAYS
  SOURCES app/felis_fw_main.cpp app/self_test.cpp ${policy_src}
  LIBS felis_firmware)
target_include_directories(felis-fw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
# The image is also a test: it must boot, accept its table and pass its self-test.
add_test(NAME target.felis_fw_selftest COMMAND felis-fw)
