# SPDX-License-Identifier: MIT
# CAN codec tests: unit tests, a bounded libFuzzer run (clang-14), the codec's arm-none-eabi
# build (no float helpers, no allocation), and the candump log readers (python-can, log2asc).

add_executable(can_codec_test codec_mit_test.cpp codec_messages_test.cpp)
target_link_libraries(can_codec_test PRIVATE felis_can_codec felis_warnings GTest::gtest_main)
gtest_discover_tests(can_codec_test PROPERTIES LABELS can)

# The portable CAN board (hal/canbus) over an in-memory frame port.
add_executable(can_board_test can_board_test.cpp)
target_link_libraries(can_board_test PRIVATE felis_hal_canbus felis_warnings GTest::gtest_main)
gtest_discover_tests(can_board_test PROPERTIES LABELS can)

# The slcan line codec (hal/canbus) of the processor-in-the-loop link.
add_executable(can_slcan_test slcan_test.cpp)
target_link_libraries(can_slcan_test PRIVATE felis_hal_canbus felis_warnings GTest::gtest_main)
gtest_discover_tests(can_slcan_test PROPERTIES LABELS can)

# --- libFuzzer target: built directly with clang-14 (the host build may be GCC) -------------
set(FELIS_CAN_FUZZ_SECONDS 20 CACHE STRING "Seconds the can_codec_fuzz ctest runs the fuzzer")
find_program(FELIS_CLANGXX_14 clang++-14)
felis_require(FELIS_CLANGXX_14 "clang++-14" "clang-14" "the codec fuzzer (can_codec_fuzz)")
# -fsanitize=fuzzer links this runtime: without it the fuzzer would fail only at build time.
file(GLOB FELIS_FUZZER_RT /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a)
felis_require(FELIS_FUZZER_RT "clang-14's libFuzzer runtime" "libclang-rt-14-dev"
              "the codec fuzzer (can_codec_fuzz)")
if(FELIS_CLANGXX_14 AND FELIS_FUZZER_RT)
  set(codec_dir ${PROJECT_SOURCE_DIR}/firmware/can)
  set(slcan_dir ${PROJECT_SOURCE_DIR}/hal/canbus)
  set(fuzz_sources
    ${CMAKE_CURRENT_SOURCE_DIR}/codec_fuzz.cpp ${codec_dir}/src/decoder.cpp
    ${codec_dir}/src/messages.cpp ${codec_dir}/src/mit.cpp ${codec_dir}/src/scaling.cpp
    ${slcan_dir}/src/slcan.cpp)
  set(fuzz_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/can_codec_fuzz)
  file(GLOB_RECURSE codec_headers ${codec_dir}/include/*.hpp
       ${slcan_dir}/include/felis/hal/canbus/slcan.hpp)
  add_custom_command(
    OUTPUT ${fuzz_bin}
    COMMAND ${FELIS_CLANGXX_14} -std=c++17 -O1 -g -Wall -Wextra -Werror
            -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
            -I${codec_dir}/include -I${slcan_dir}/include ${fuzz_sources} -o ${fuzz_bin}
    DEPENDS ${fuzz_sources} ${codec_headers}
    COMMENT "clang-14 libFuzzer + ASan + UBSan: can_codec_fuzz"
    VERBATIM)
  add_custom_target(can_codec_fuzz ALL DEPENDS ${fuzz_bin})
  add_test(NAME can_codec_fuzz
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${fuzz_bin} ${FELIS_CAN_FUZZ_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
  set_tests_properties(can_codec_fuzz PROPERTIES LABELS "can;fuzz" TIMEOUT 120)
endif()

# --- the codec must build for Cortex-M3 with no float helpers and no allocation -------------
find_program(FELIS_ARM_GXX arm-none-eabi-g++)
felis_require(FELIS_ARM_GXX "arm-none-eabi-g++"
              "gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib"
              "the codec's Cortex-M3 build check (can_codec_cortexm3_build)")
if(FELIS_ARM_GXX)
  add_test(NAME can_codec_cortexm3_build
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_cortexm_build.sh ${FELIS_ARM_GXX}
                   ${PROJECT_SOURCE_DIR}/firmware/can ${CMAKE_CURRENT_BINARY_DIR}/cortexm)
  set_tests_properties(can_codec_cortexm3_build PROPERTIES LABELS can TIMEOUT 120)
endif()

# --- hal/socketcan parts that need no kernel CAN, and the candump log readers --------------
if(NOT TARGET felis_hal_socketcan)
  # Not a missing package: the backend is part of this tree (hal/socketcan).
  if(FELIS_REQUIRE_ALL)
    message(FATAL_ERROR "tests/can: the SocketCAN backend (target felis_hal_socketcan) is not in "
                        "this build: its host tests and the candump log readers would be lost")
  endif()
  message(WARNING "no felis_hal_socketcan: the SocketCAN host tests and the candump log readers "
                  "left out (FELIS_REQUIRE_ALL=OFF)")
  return()
endif()
add_executable(can_socketcan_host_test socketcan_host_test.cpp)
target_link_libraries(can_socketcan_host_test PRIVATE felis_hal_socketcan felis_warnings
                      GTest::gtest_main)
gtest_discover_tests(can_socketcan_host_test PROPERTIES LABELS can)

# check_logs.py reads the logs with python-can, converts them with can-utils' log2asc and
# decodes them with canmatrix's DBC reader (a step it skips where canmatrix is missing).
find_program(FELIS_LOG2ASC log2asc)
felis_require(FELIS_LOG2ASC "log2asc" "can-utils" "the candump log readers (can_log_readers)")
felis_require_python_modules(FELIS_PY_CAN can canmatrix.formats)
felis_require(FELIS_PY_CAN "the python3 modules can and canmatrix" "python3-can python3-canmatrix"
              "the candump log readers (can_log_readers)")
if(FELIS_LOG2ASC AND FELIS_PY_CAN)
  add_executable(can_log_writer can_log_writer.cpp)
  target_link_libraries(can_log_writer PRIVATE felis_hal_socketcan felis_warnings)
  set(log_file ${CMAKE_CURRENT_BINARY_DIR}/readers/sweep.log)
  add_test(NAME can_log_readers
           COMMAND sh -c "mkdir -p \"$1\" && \"$2\" \"$3\" && /usr/bin/python3 \"$4\" --dbc \"$5\" --log \"$3\""
                   can_log_readers ${CMAKE_CURRENT_BINARY_DIR}/readers $<TARGET_FILE:can_log_writer>
                   ${log_file} ${PROJECT_SOURCE_DIR}/tests/hil/check_logs.py
                   ${PROJECT_SOURCE_DIR}/dbc/felis.dbc)
  set_tests_properties(can_log_readers PROPERTIES LABELS can TIMEOUT 60)
endif()
