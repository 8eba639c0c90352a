# SPDX-License-Identifier: MIT
# The MuJoCo copy of the robot (Debian libmujoco-dev 2.2.2; its CMake config needs libqhull-dev):
# an independent physics engine for cross-engine tests and benchmarks, host only.
find_package(mujoco QUIET)
felis_require(mujoco_FOUND "MuJoCo (its CMake config, with the qhull and OpenGL it asks for)"
              "libmujoco-dev libqhull-dev libopengl-dev libglx-dev libgl-dev"
              "the MuJoCo cross-engine tests (label mujoco) and the plant benchmark")
if(NOT mujoco_FOUND)
  return()
endif()

add_library(felis_mujoco STATIC
  src/mjcf.cpp
  src/robot.cpp
  src/replay.cpp)
target_include_directories(felis_mujoco PUBLIC include)
target_link_libraries(felis_mujoco
  PUBLIC felis_sim Eigen3::Eigen
  PRIVATE mujoco::mujoco felis_warnings)
