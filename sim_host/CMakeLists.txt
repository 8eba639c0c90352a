# SPDX-License-Identifier: MIT
# The Bullet plant (double precision) and its drivers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

add_library(felis_sim STATIC
  src/robot_params.cpp
  src/robot_model.cpp
  src/posture.cpp
  src/servo_model.cpp
  src/imu_model.cpp
  src/plant.cpp
  src/open_loop.cpp
  src/trace.cpp
  src/policy_file.cpp
  src/closed_loop.cpp
  src/sarsa.cpp
  src/symmetry.cpp
  src/trainer.cpp
  src/rollout.cpp
  src/planner.cpp
  src/variation.cpp
  src/state_spaces.cpp
  src/evaluation.cpp
  src/bus_model.cpp
  src/bus_loop.cpp
  src/device_bus.cpp
  src/faults.cpp
  src/file_read.cpp
  src/work_pool.cpp
  src/result_pack.cpp)
target_include_directories(felis_sim PUBLIC include)
target_compile_definitions(felis_sim PRIVATE FELIS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(felis_sim
  PUBLIC Eigen3::Eigen felis_hal felis_hal_sim felis_hal_canbus felis_firmware
  PRIVATE PkgConfig::BULLET64 nlohmann_json::nlohmann_json felis_warnings Threads::Threads)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/CMakeLists.txt)
  add_subdirectory(mujoco)  # felis_mujoco: the MuJoCo copy for cross-engine tests
endif()
