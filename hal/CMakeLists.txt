# SPDX-License-Identifier: MIT
# hal/include: the interfaces the firmware core talks through (only firmware types).
add_library(felis_hal INTERFACE)
target_include_directories(felis_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(felis_hal INTERFACE felis_firmware)

# The portable CAN board, for every build; then one backend family per build tree.
add_subdirectory(canbus)
if(FELIS_TARGET STREQUAL "host")
  add_subdirectory(sim)
  add_subdirectory(socketcan)
else()
  add_subdirectory(cortexm)
endif()
