# SPDX-License-Identifier: MIT
# Plant benchmarks: Bullet plant and its MuJoCo copy, steps/s and falls/s on one core, with
# each engine's angular momentum drift; Sarsa episodes/s with 1 and 2 threads. Smoke-run once
# by ctest. felis_mujoco is absent only with FELIS_REQUIRE_ALL=OFF, whose configure warned.
if(TARGET felis_mujoco)
  add_executable(felis_sim_bench bench_plant.cpp)
  target_link_libraries(felis_sim_bench PRIVATE felis_mujoco felis_sim benchmark::benchmark
                                                felis_warnings)
  add_test(NAME sim.bench.smoke COMMAND felis_sim_bench --benchmark_min_time=0.01)
  set_tests_properties(sim.bench.smoke PROPERTIES LABELS "bench;sim")
endif()
add_executable(felis_train_bench bench_train.cpp)
target_link_libraries(felis_train_bench PRIVATE felis_sim benchmark::benchmark felis_warnings)
add_test(NAME sim.bench.train.smoke COMMAND felis_train_bench --benchmark_min_time=0.01)
set_tests_properties(sim.bench.train.smoke PROPERTIES LABELS "bench;sim")
