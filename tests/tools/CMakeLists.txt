# SPDX-License-Identifier: MIT
# The progress line's rate estimator (header-only, tools/felis).
add_executable(test_tools recent_rate_test.cpp)
target_include_directories(test_tools PRIVATE ${CMAKE_SOURCE_DIR}/tools/felis)
target_link_libraries(test_tools PRIVATE GTest::gtest_main felis_warnings)
gtest_discover_tests(test_tools DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "tools")

# The demo report (felis demo): its data equal the run's, and the page works in headless
# Chromium. Needs node, Debian's chromium and `npm ci` in tools/report (tools/setup-debian.sh).
find_program(FELIS_NODE node REQUIRED)
set(report_dir ${CMAKE_SOURCE_DIR}/tools/report)
set(policies_dir ${CMAKE_SOURCE_DIR}/config/policies)

add_test(NAME felis_demo_data
         COMMAND ${FELIS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report_data_test.mjs
                 --felis $<TARGET_FILE:felis> --out ${CMAKE_CURRENT_BINARY_DIR}/report-data
                 --policies ${policies_dir})
# Screenshots (scene at two times, each section, the full page) land in report-browser/.
add_test(NAME felis_demo_browser
         COMMAND ${FELIS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.mjs
                 --felis $<TARGET_FILE:felis> --out ${CMAKE_CURRENT_BINARY_DIR}/report-browser
                 --report-dir ${report_dir} --policies ${policies_dir})
set_tests_properties(felis_demo_data felis_demo_browser PROPERTIES LABELS "tools;demo" TIMEOUT 120)

# The README and docs/ name only what the repo has; the README's commands answer --help.
add_test(NAME felis_docs_links
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py
                 --root ${CMAKE_SOURCE_DIR} --bin $<TARGET_FILE_DIR:felis>)
set_tests_properties(felis_docs_links PROPERTIES LABELS "tools;cli" TIMEOUT 60)
