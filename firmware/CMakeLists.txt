# SPDX-License-Identifier: MIT
# The firmware core: integer-only, allocation-free, no exceptions or RTTI. Built the same for
# the host (tests) and for Cortex-M (cross presets); nothing host-only belongs here.
set(FELIS_FW_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen/include)
set(FELIS_FW_CONSTANTS ${FELIS_FW_GEN_DIR}/felis/fw/robot_constants.hpp)
add_custom_command(
  OUTPUT ${FELIS_FW_CONSTANTS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FELIS_FW_GEN_DIR}/felis/fw
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen/gen_constants.py
          ${FELIS_CONFIG_DIR}/robot.json ${FELIS_FW_CONSTANTS}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen/gen_constants.py ${FELIS_CONFIG_DIR}/robot.json
  COMMENT "Generating robot_constants.hpp from config/robot.json"
  VERBATIM)
add_custom_target(felis_firmware_constants DEPENDS ${FELIS_FW_CONSTANTS})

add_library(felis_firmware STATIC
  src/build_checks.cpp
  src/controller.cpp
  src/estimator.cpp
  src/fixed_math.cpp
  src/posture.cpp
  src/qtable.cpp
  src/quaternion.cpp
  src/state.cpp
  ${FELIS_FW_CONSTANTS})
add_dependencies(felis_firmware felis_firmware_constants)
target_include_directories(felis_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                 ${FELIS_FW_GEN_DIR})
target_compile_options(felis_firmware PRIVATE -fno-exceptions -fno-rtti)
target_link_libraries(felis_firmware PRIVATE felis_warnings)

# The CAN codec (MIT servo protocol, IMU, telemetry, lockstep frames), same rules.
add_subdirectory(can)
