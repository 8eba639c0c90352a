# SPDX-License-Identifier: MIT
# Placeholder until the firmware core lands (issue 3).
add_library(felis_firmware INTERFACE)
target_include_directories(felis_firmware INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
