# SPDX-License-Identifier: MIT
# Firmware core benchmarks: ns per tick (Google Benchmark) and instructions per tick
# (callgrind_ticks.sh over felis_fw_tick_count). Smoke-run once by ctest.
add_library(felis_fw_bench_fixture STATIC tick_fixture.cpp)
target_include_directories(felis_fw_bench_fixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(felis_fw_bench_fixture PUBLIC felis_firmware PRIVATE felis_warnings)

add_executable(felis_fw_bench bench_tick.cpp)
target_link_libraries(felis_fw_bench PRIVATE felis_fw_bench_fixture felis_fw_test_support
                                             benchmark::benchmark felis_warnings)
add_test(NAME fw.bench.smoke COMMAND felis_fw_bench --benchmark_min_time=0.01)
set_tests_properties(fw.bench.smoke PROPERTIES LABELS "bench;firmware")

add_executable(felis_fw_tick_count tick_count.cpp)
target_link_libraries(felis_fw_tick_count PRIVATE felis_fw_bench_fixture felis_fw_test_support
                                                  felis_warnings)
# valgrind cannot run sanitized binaries: the callgrind smoke run is for plain builds only.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  find_program(FELIS_VALGRIND valgrind)
  felis_require(FELIS_VALGRIND "valgrind" "valgrind" "the callgrind smoke run (fw.bench.callgrind)")
endif()
if(FELIS_VALGRIND AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME fw.bench.callgrind
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/callgrind_ticks.sh
                   $<TARGET_FILE:felis_fw_tick_count> 200)
  set_tests_properties(fw.bench.callgrind PROPERTIES LABELS "bench;firmware" TIMEOUT 120)
endif()
