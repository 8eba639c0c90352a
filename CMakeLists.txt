# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(felis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# FELIS_TARGET selects the one HAL backend family a build tree links:
#   host   - host tools, Bullet plant, hal/sim and hal/socketcan, host tests
#   cortexm - the firmware image and target tests (set by toolchain/arm-none-eabi.cmake)
set(FELIS_TARGET "host" CACHE STRING "host or cortexm")
set_property(CACHE FELIS_TARGET PROPERTY STRINGS host cortexm)

# Warnings are errors on the project's own code only (interface targets carry them).
add_library(felis_warnings INTERFACE)
target_compile_options(felis_warnings INTERFACE -Wall -Wextra -Werror -Wshadow -Wconversion
                       -Wno-sign-conversion)

include(cmake/felis_require.cmake)  # FELIS_REQUIRE_ALL, felis_require()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(FELIS_CONFIG_DIR ${CMAKE_SOURCE_DIR}/config)

enable_testing()
add_subdirectory(firmware)
add_subdirectory(hal)

if(FELIS_TARGET STREQUAL "host")
  add_subdirectory(sim_host)
  add_subdirectory(tools)
endif()
add_subdirectory(tests)
