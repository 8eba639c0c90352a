# SPDX-License-Identifier: MIT
# The progress line's rate estimator (header-only, tools/felis).
add_executable(test_tools recent_rate_test.cpp)
target_include_directories(test_tools PRIVATE ${CMAKE_SOURCE_DIR}/tools/felis)
target_link_libraries(test_tools PRIVATE GTest::gtest_main felis_warnings)
gtest_discover_tests(test_tools DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "tools")

# The lockstep bus plant of felis plant/pil against the firmware over an in-memory link: the
# same faults land as in process (no VM needed).
find_package(nlohmann_json REQUIRED)
add_executable(test_plant_loopback plant_loopback_test.cpp
               ${CMAKE_SOURCE_DIR}/tools/felis/plant_lockstep.cpp
               ${CMAKE_SOURCE_DIR}/tools/felis/plant_bus.cpp)
target_include_directories(test_plant_loopback PRIVATE ${CMAKE_SOURCE_DIR}/tools/felis)
target_link_libraries(test_plant_loopback PRIVATE felis_sim felis_hal_socketcan
                      nlohmann_json::nlohmann_json GTest::gtest_main felis_warnings)
gtest_discover_tests(test_plant_loopback DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "sim;tools")

# A missing test dependency stops the default configure (cmake/felis_require.cmake).
add_test(NAME felis_configure_requires_all
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/configure-require
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/configure_require.cmake)
set_tests_properties(felis_configure_requires_all PROPERTIES LABELS "tools" TIMEOUT 180)

# The README and docs/ name only what the repo has; the README's commands answer --help.
add_test(NAME felis_docs_links
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py
                 --root ${CMAKE_SOURCE_DIR} --bin $<TARGET_FILE_DIR:felis>)
set_tests_properties(felis_docs_links PROPERTIES LABELS "tools;cli" TIMEOUT 60)

# The demo report (felis demo): its data equal the run's, and the page works in headless
# Chromium. Needs node, Debian's chromium and `npm ci` in tools/report (tools/setup-debian.sh).
find_program(FELIS_NODE node)
felis_require(FELIS_NODE "node" "nodejs" "the demo report tests (label demo)")
find_program(FELIS_CHROMIUM NAMES chromium PATHS /usr/bin NO_DEFAULT_PATH)
felis_require(FELIS_CHROMIUM "/usr/bin/chromium" "chromium" "the demo report tests (label demo)")
set(report_dir ${CMAKE_SOURCE_DIR}/tools/report)
set(policies_dir ${CMAKE_SOURCE_DIR}/config/policies)
# three (inlined into the page) and playwright-core come from npm, not from a Debian package.
if(EXISTS ${report_dir}/node_modules/three/package.json AND
   EXISTS ${report_dir}/node_modules/playwright-core/package.json)
  set(FELIS_REPORT_NPM TRUE)
endif()
felis_require_remedy(FELIS_REPORT_NPM "tools/report/node_modules (three, playwright-core)"
                     "run `npm ci` in tools/report (tools/setup-debian.sh does)"
                     "the demo report tests (label demo)")
if(NOT (FELIS_NODE AND FELIS_CHROMIUM AND FELIS_REPORT_NPM))
  return()
endif()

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
