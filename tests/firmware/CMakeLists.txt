# SPDX-License-Identifier: MIT
# Host tests of the firmware core (GoogleTest), the golden-vector generator and the
# no-allocation check. libfixmath (Debian libfixmath-dev) is a second oracle, host only.
find_library(FELIS_FIXMATH_LIB NAMES libfixmath fixmath REQUIRED)
find_path(FELIS_FIXMATH_INCLUDE libfixmath/fixmath.h REQUIRED)
set(FELIS_TEST_DATA_DIR ${CMAKE_SOURCE_DIR}/tests/data)

add_library(felis_fw_test_support STATIC trace.cpp reference_filter.cpp synthetic_table.cpp
                                         golden_make.cpp)
target_include_directories(felis_fw_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(felis_fw_test_support PUBLIC
                           FELIS_TEST_DATA_DIR="${FELIS_TEST_DATA_DIR}")
target_link_libraries(felis_fw_test_support PUBLIC felis_firmware PRIVATE felis_warnings)

add_executable(felis_fw_tests
  fixed_test.cpp fixed_math_test.cpp state_test.cpp qtable_test.cpp pd_test.cpp
  estimator_test.cpp controller_test.cpp golden_test.cpp runner_test.cpp constants_test.cpp
  exactness_test.cpp deployable_policy_test.cpp)
target_include_directories(felis_fw_tests PRIVATE ${FELIS_FIXMATH_INCLUDE})
target_compile_definitions(felis_fw_tests PRIVATE FELIS_ROBOT_JSON="${FELIS_CONFIG_DIR}/robot.json"
                           FELIS_POLICIES_DIR="${FELIS_CONFIG_DIR}/policies")
target_link_libraries(felis_fw_tests PRIVATE felis_fw_test_support felis_hal ${FELIS_FIXMATH_LIB}
                                             GTest::gtest_main felis_warnings)
gtest_discover_tests(felis_fw_tests TEST_PREFIX "fw." PROPERTIES LABELS firmware)

add_executable(felis_fw_noalloc_test noalloc_test.cpp)
target_link_libraries(felis_fw_noalloc_test PRIVATE felis_fw_test_support felis_warnings)
add_test(NAME fw.NoAllocation COMMAND felis_fw_noalloc_test)
set_tests_properties(fw.NoAllocation PROPERTIES LABELS firmware)

add_test(NAME fw.GenConstantsRefusesIncompleteFile
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/gen_constants_errors.sh
                 ${CMAKE_SOURCE_DIR}/firmware/gen/gen_constants.py)
set_tests_properties(fw.GenConstantsRefusesIncompleteFile PROPERTIES LABELS firmware)

add_executable(felis_golden_gen golden_gen.cpp)
target_link_libraries(felis_golden_gen PRIVATE felis_fw_test_support felis_warnings)

# Regenerate the committed golden files: cmake --build <dir> --target felis_golden_files
add_custom_target(felis_golden_files
  COMMAND felis_golden_gen ${FELIS_TEST_DATA_DIR}/fall_180.csv
          ${FELIS_TEST_DATA_DIR}/golden_fall_180.bin
  COMMAND felis_golden_gen ${FELIS_TEST_DATA_DIR}/fall_90.csv
          ${FELIS_TEST_DATA_DIR}/golden_fall_90.bin
  COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis> -DGEN=$<TARGET_FILE:felis_golden_gen>
          -DTABLE=${CMAKE_SOURCE_DIR}/config/policies/extended.fpol -DDATA=${FELIS_TEST_DATA_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/golden_extended -DWRITE=1
          -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_extended.cmake
  DEPENDS felis_golden_gen felis
  COMMENT "Regenerating tests/data/golden_*.bin")
# The extended-policy golden falls are what the plant and the controller give today.
add_test(NAME fw_golden_extended_reproduces
         COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
                 -DGEN=$<TARGET_FILE:felis_golden_gen>
                 -DTABLE=${CMAKE_SOURCE_DIR}/config/policies/extended.fpol
                 -DDATA=${FELIS_TEST_DATA_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/golden_extended
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_extended.cmake)
set_tests_properties(fw_golden_extended_reproduces PROPERTIES LABELS "sim" TIMEOUT 300)
