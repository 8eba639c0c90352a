# SPDX-License-Identifier: MIT
# Cross-engine tests: the Bullet plant against the MuJoCo copy (sim_host/mujoco). Added by the
# block at the end of tests/sim/CMakeLists.txt when felis_mujoco exists.
find_package(mujoco REQUIRED)
add_executable(test_cross_engine ../test_cross_engine.cpp ../test_policy_physics.cpp)
target_link_libraries(test_cross_engine PRIVATE felis_mujoco felis_sim mujoco::mujoco
                      GTest::gtest_main felis_warnings)
gtest_discover_tests(test_cross_engine DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)
# gtest_discover_tests flattens a list-valued LABELS; the directory label adds "mujoco".
set_property(DIRECTORY PROPERTY LABELS mujoco)
