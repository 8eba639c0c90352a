# SPDX-License-Identifier: MIT
# Target benchmark support (added to the cross builds by tests/target/CMakeLists.txt): the
# marker functions the instruction-count plugin watches, and the plugin's self-test image.
# The figures themselves come from target_bench.py (not a pass/fail test).
add_library(felis_bench_markers OBJECT bench_markers.cpp)
target_include_directories(felis_bench_markers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(felis_bench_markers PRIVATE felis_warnings)

felis_add_image(target_insncount_selftest SOURCES plugin_selftest.cpp LIBS felis_bench_markers)

# Smoke run of the benchmark machinery, once: builds the plugin with the host C compiler and
# checks it counts the 100-NOP region exactly.
add_test(NAME target.bench.insncount_exact
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/target_bench.py --selftest
                 --build-dir ${CMAKE_BINARY_DIR})
