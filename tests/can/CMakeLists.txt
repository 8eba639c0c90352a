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
if(FELIS_CLANGXX_14)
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
else()
  message(STATUS "clang++-14 not found: can_codec_fuzz is not built")
endif()

# --- the codec must build for Cortex-M3 with no float helpers and no allocation -------------
find_program(FELIS_ARM_GXX arm-none-eabi-g++)
if(FELIS_ARM_GXX)
  add_test(NAME can_codec_cortexm3_build
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_cortexm_build.sh ${FELIS_ARM_GXX}
                   ${PROJECT_SOURCE_DIR}/firmware/can ${CMAKE_CURRENT_BINARY_DIR}/cortexm)
  set_tests_properties(can_codec_cortexm3_build PROPERTIES LABELS can TIMEOUT 120)
endif()

# --- hal/socketcan parts that need no kernel CAN, and the candump log readers --------------
if(TARGET felis_hal_socketcan)
  add_executable(can_socketcan_host_test socketcan_host_test.cpp)
  target_link_libraries(can_socketcan_host_test PRIVATE felis_hal_socketcan felis_warnings
                        GTest::gtest_main)
  gtest_discover_tests(can_socketcan_host_test PROPERTIES LABELS can)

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
