# SPDX-License-Identifier: MIT
# Target tests: Cortex-M images run under qemu-system-arm through CMAKE_CROSSCOMPILING_EMULATOR
# (toolchain/qemu-run.sh). Pass/fail is the guest's exit status only: never add a
# PASS_REGULAR_EXPRESSION (it would override the exit status).
set(expect_status ${CMAKE_CURRENT_SOURCE_DIR}/expect_status.cmake)

# Benchmark support lives with the benchmarks (tests/bench/target) but builds in cross trees;
# first, since the golden replay links its markers.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../bench/target ${CMAKE_CURRENT_BINARY_DIR}/bench)

# Board support: reset, .data/.bss, SysTick time base, console, stack reserve.
felis_add_image(target_boot SOURCES boot_test.cpp)
add_test(NAME target.boot COMMAND target_boot)

# Harness self-tests: a non-zero status and a fault really come back as that status.
felis_add_image(target_exit_status SOURCES exit_status.cpp)
add_test(NAME target.harness.exit_status_propagates
         COMMAND ${CMAKE_COMMAND} -DEXPECT=3
                 "-DCMD=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:target_exit_status>"
                 -P ${expect_status})
felis_add_image(target_div0_trap SOURCES div0_trap.cpp)
add_test(NAME target.harness.div0_faults
         COMMAND ${CMAKE_COMMAND} -DEXPECT=99 "-DOUTPUT_MATCH=FAULT: exception 6 "
                 "-DCMD=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:target_div0_trap>"
                 -P ${expect_status})

# Gate self-tests: deliberately bad images, linked WITHOUT the POST_BUILD gate (they would fail
# the build), that the gate script must reject.
add_executable(target_bad_alloc bad_alloc.cpp)
target_link_libraries(target_bad_alloc PRIVATE felis_cortexm felis_cortexm_console_semihost)
# (The real images do not even link an allocation: without libnosys, operator new's abort path
# has no _exit/_kill/_sbrk. nosys.specs and a local _sbrk make this one link, to test the gate.)
target_link_options(target_bad_alloc PRIVATE -T${FELIS_TOOLCHAIN_DIR}/ld/${FELIS_BOARD}.ld
                    -L${FELIS_TOOLCHAIN_DIR}/ld --specs=nosys.specs)
set_target_properties(target_bad_alloc PROPERTIES SUFFIX .elf)
add_test(NAME target.gate.rejects_allocation
         COMMAND ${CMAKE_COMMAND} -DEXPECT=1 "-DOUTPUT_MATCH=_Znwj"
                 "-DCMD=sh;${FELIS_TOOLCHAIN_DIR}/check_image.sh;$<TARGET_FILE:target_bad_alloc>"
                 -P ${expect_status})
if(NOT FELIS_BOARD_HAS_FPU)
  add_executable(target_bad_float bad_float.cpp)
  target_link_libraries(target_bad_float PRIVATE felis_cortexm felis_cortexm_console_semihost)
  target_link_options(target_bad_float PRIVATE -T${FELIS_TOOLCHAIN_DIR}/ld/${FELIS_BOARD}.ld
                      -L${FELIS_TOOLCHAIN_DIR}/ld)
  set_target_properties(target_bad_float PROPERTIES SUFFIX .elf)
  add_test(NAME target.gate.rejects_float_helpers
           COMMAND ${CMAKE_COMMAND} -DEXPECT=1 "-DOUTPUT_MATCH=__aeabi_fmul"
                   "-DCMD=sh;${FELIS_TOOLCHAIN_DIR}/check_image.sh;--no-float;$<TARGET_FILE:target_bad_float>"
                   -P ${expect_status})
endif()

# The firmware core's building blocks on the target CPU, against exact known values.
felis_add_image(target_firmware_core SOURCES firmware_core_test.cpp LIBS felis_firmware)
add_test(NAME target.firmware_core COMMAND target_firmware_core)

# Golden vectors: the host-recorded falls (tests/data/golden_*.bin, written by the firmware
# tests' felis_golden_gen) replayed through the controller on the target, bit for bit.
set(golden_format ${CMAKE_SOURCE_DIR}/tests/firmware/golden_format.hpp)
if(EXISTS ${golden_format})
  felis_add_image(target_golden_replay SOURCES golden_replay.cpp
                  LIBS felis_firmware felis_bench_markers)
  target_include_directories(target_golden_replay PRIVATE ${CMAKE_SOURCE_DIR}/tests/firmware)
  file(GLOB golden_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/data/golden_*.bin)
  list(SORT golden_files)
  if(NOT golden_files)
    # The format exists but no recorded fall: that is a failure, not a skipped test.
    add_test(NAME target.golden.files_present COMMAND ${CMAKE_COMMAND} -E false)
  endif()
  foreach(file ${golden_files})
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME target.golden.${stem} COMMAND target_golden_replay ${file})
  endforeach()
  # The comparison can fail: one psi LSB changed in record 700 (CRC re-sealed) is caught.
  if(golden_files)
    list(GET golden_files 0 golden_first)
    set(golden_bad ${CMAKE_CURRENT_BINARY_DIR}/golden_one_lsb_off.bin)
    add_custom_command(OUTPUT ${golden_bad}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/corrupt_golden.py ${golden_first}
              ${golden_bad} 700
      DEPENDS ${golden_first} ${CMAKE_CURRENT_SOURCE_DIR}/corrupt_golden.py VERBATIM)
    add_custom_target(target_golden_bad_file ALL DEPENDS ${golden_bad})
    add_test(NAME target.golden.detects_mismatch
             COMMAND ${CMAKE_COMMAND} -DEXPECT=1 "-DOUTPUT_MATCH= 1 mismatches \\(first at record 700\\)"
                     "-DCMD=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:target_golden_replay>;${golden_bad}"
                     -P ${expect_status})
  endif()
  # The fall the benchmark replays (target_bench.py reads this): the 180 deg one if present.
  set(bench_fall ${CMAKE_SOURCE_DIR}/tests/data/golden_fall_180.bin)
  if(NOT EXISTS ${bench_fall} AND golden_files)
    list(GET golden_files 0 bench_fall)
  endif()
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/bin/target_golden_replay.args CONTENT "${bench_fall}\n")
endif()
