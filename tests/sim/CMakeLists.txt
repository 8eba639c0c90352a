# SPDX-License-Identifier: MIT
# Plant tests: physics checked against independent expectations.
add_executable(test_sim
  test_robot_params.cpp
  test_robot_model.cpp
  test_free_fall.cpp
  test_imu.cpp
  test_closed_loop.cpp
  test_planner.cpp
  test_symmetry.cpp
  test_rollout.cpp
  test_bus_model.cpp
  test_work_pool.cpp
  test_faults.cpp
  test_bus_loop.cpp)
target_link_libraries(test_sim PRIVATE felis_sim GTest::gtest_main felis_warnings)
target_compile_definitions(test_sim PRIVATE FELIS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "sim")

# The command line: bad input gives a clear error and a non-zero exit.
add_test(NAME felis_drop_cli COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/drop_cli.cmake)
set_tests_properties(felis_drop_cli PROPERTIES LABELS "sim;cli")
add_test(NAME felis_input_cli COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/input -DROBOT=${CMAKE_SOURCE_DIR}/config/robot.json
         -P ${CMAKE_CURRENT_SOURCE_DIR}/input_cli.cmake)
set_tests_properties(felis_input_cli PROPERTIES LABELS "sim;cli" TIMEOUT 300)
add_test(NAME felis_fault_cli COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -P ${CMAKE_CURRENT_SOURCE_DIR}/fault_cli.cmake)
set_tests_properties(felis_fault_cli PROPERTIES LABELS "sim;cli" TIMEOUT 300)

# felis export: the deployable form (one action per state); errors, no partial files.
add_test(NAME felis_export_cli COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/export -DPOLICIES=${CMAKE_SOURCE_DIR}/config/policies
         -P ${CMAKE_CURRENT_SOURCE_DIR}/export_cli.cmake)
# The committed config/policies/*.fpol are what `felis export` writes from the *.qtab today.
add_test(NAME felis_export_matches_committed COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/export_committed -DCOMMITTED=ON
         -DPOLICIES=${CMAKE_SOURCE_DIR}/config/policies -P ${CMAKE_CURRENT_SOURCE_DIR}/export_cli.cmake)
# The deployable files fly as their Q-value tables: felis eval and drop JSON byte for byte.
add_test(NAME felis_deployable_policy_eval_drop_same COMMAND ${CMAKE_COMMAND}
         -DFELIS=$<TARGET_FILE:felis> -DPOLICIES=${CMAKE_SOURCE_DIR}/config/policies
         -P ${CMAKE_CURRENT_SOURCE_DIR}/deployable_flight.cmake)
set_tests_properties(felis_export_cli felis_export_matches_committed
                     felis_deployable_policy_eval_drop_same PROPERTIES LABELS "sim;cli" TIMEOUT 300)

# ---- MuJoCo cross-engine tests (tests/sim/mujoco builds test_cross_engine.cpp) ----
# felis_mujoco is absent only with FELIS_REQUIRE_ALL=OFF, whose configure warned.
if(TARGET felis_mujoco)
  add_subdirectory(mujoco)
endif()

# The committed extended policy on the README's random:50 set (about 6 s on one core).
add_test(NAME felis_extended_random50 COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -P ${CMAKE_CURRENT_SOURCE_DIR}/extended_random50.cmake)
set_tests_properties(felis_extended_random50 PROPERTIES LABELS "sim" TIMEOUT 300)

add_test(NAME felis_train_cli COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/train
         -DGOLDEN=${CMAKE_SOURCE_DIR}/tests/data/train/paper-16ep-seed7.qtab
         -P ${CMAKE_CURRENT_SOURCE_DIR}/train_cli.cmake)
set_tests_properties(felis_train_cli PROPERTIES LABELS "sim;cli" TIMEOUT 300)

add_test(NAME felis_improve_cli COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/improve -DPOLICIES=${CMAKE_SOURCE_DIR}/config/policies
         -P ${CMAKE_CURRENT_SOURCE_DIR}/improve_cli.cmake)
set_tests_properties(felis_improve_cli PROPERTIES LABELS "sim;cli" TIMEOUT 600)

# The committed paper-mode policy is what `felis train --mode paper` (all defaults) trains: the
# whole 5000-episode run, compared byte for byte (about 4 min on 2 cores).
add_test(NAME felis_train_reproduces_paper COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/train_paper
         -DPOLICIES=${CMAKE_SOURCE_DIR}/config/policies -P ${CMAKE_CURRENT_SOURCE_DIR}/train_repro.cmake)
set_tests_properties(felis_train_reproduces_paper PROPERTIES LABELS "sim;cli;train" TIMEOUT 1200)

# The committed extended policy's run is too long for CI: its first episodes, line for line.
add_test(NAME felis_train_reproduces_extended_start COMMAND ${CMAKE_COMMAND}
         -DFELIS=$<TARGET_FILE:felis> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/train_extended
         -DPOLICIES=${CMAKE_SOURCE_DIR}/config/policies
         -P ${CMAKE_CURRENT_SOURCE_DIR}/train_repro_extended.cmake)
set_tests_properties(felis_train_reproduces_extended_start PROPERTIES LABELS "sim;cli;train"
                     TIMEOUT 120)

# The committed extended policy is felis improve's run from the Sarsa table: too long for CI,
# the first drops of each of its three iterations, line for line. Iteration k starts from the
# committed table of iteration k - 1; STATS are the [sampled, changed] states the iterations
# before it printed (config/policies/README.md).
set(improve_stats_2 "[276,56]")
set(improve_stats_3 "${improve_stats_2},[250,24]")
foreach(k 1 2 3)
  set(name felis_improve_reproduces_extended_iteration${k})
  if(k EQUAL 1)
    set(name felis_improve_reproduces_extended_start)
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND}
           -DFELIS=$<TARGET_FILE:felis> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/improve_extended${k}
           -DPOLICIES=${CMAKE_SOURCE_DIR}/config/policies -DITERATION=${k}
           -DSTATS=${improve_stats_${k}} -P ${CMAKE_CURRENT_SOURCE_DIR}/improve_repro.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "sim;cli;train" TIMEOUT 300)
endforeach()
