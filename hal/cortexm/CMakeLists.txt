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

# ---- The firmware image felis-fw.elf -------------------------------------------------------
# The policy table embedded in flash: a committed table file (first existing candidate, or
# -DFELIS_DEFAULT_POLICY=path). Until trained tables exist (issue 4) the candidates are the
# firmware tests' golden-fall table; failing that, a deterministic synthetic table generated
# at build time from the documented format (toolchain/gen_synthetic_policy.py).
set(_policy_candidates
    ${CMAKE_SOURCE_DIR}/config/policy/default.fqtb
    ${CMAKE_SOURCE_DIR}/tests/data/golden_policy.fqtb)
set(_policy_default "")
foreach(candidate ${_policy_candidates})
  if(_policy_default STREQUAL "" AND EXISTS ${candidate})
    set(_policy_default ${candidate})
  endif()
endforeach()
set(FELIS_DEFAULT_POLICY "${_policy_default}" CACHE FILEPATH
    "Policy table embedded in felis-fw.elf (empty: generate the synthetic one)")
set(policy_src ${CMAKE_CURRENT_BINARY_DIR}/gen/default_policy.cpp)
if(FELIS_DEFAULT_POLICY STREQUAL "")
  set(policy_bin ${CMAKE_CURRENT_BINARY_DIR}/gen/synthetic_policy.fqtb)
  add_custom_command(OUTPUT ${policy_bin}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gen
    COMMAND ${Python3_EXECUTABLE} ${FELIS_TOOLCHAIN_DIR}/gen_synthetic_policy.py ${policy_bin}
    DEPENDS ${FELIS_TOOLCHAIN_DIR}/gen_synthetic_policy.py
    COMMENT "Generating the synthetic policy table (no committed policy file)"
    VERBATIM)
  message(STATUS "felis-fw: no committed policy table, embedding a synthetic one")
else()
  set(policy_bin ${FELIS_DEFAULT_POLICY})
  message(STATUS "felis-fw: embedding policy table ${FELIS_DEFAULT_POLICY}")
endif()
add_custom_command(OUTPUT ${policy_src}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gen
  COMMAND ${Python3_EXECUTABLE} ${FELIS_TOOLCHAIN_DIR}/embed_blob.py ${policy_bin} ${policy_src}
          felis::hal::cortexm kDefaultPolicy
  DEPENDS ${policy_bin} ${FELIS_TOOLCHAIN_DIR}/embed_blob.py
  COMMENT "Embedding the policy table into flash"
  VERBATIM)

felis_add_image(felis-fw CONSOLE uart
  SOURCES app/felis_fw_main.cpp app/self_test.cpp ${policy_src}
  LIBS felis_firmware)
target_include_directories(felis-fw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
# The image is also a test: it must boot, accept its table and pass its self-test.
add_test(NAME target.felis_fw_selftest COMMAND felis-fw)
