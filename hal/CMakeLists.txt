# SPDX-License-Identifier: MIT
# hal/include: the interfaces the firmware core talks through (only firmware types).
add_library(felis_hal INTERFACE)
target_include_directories(felis_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(felis_hal INTERFACE felis_firmware)

# One backend family per build tree.
if(FELIS_TARGET STREQUAL "host")
  foreach(backend sim socketcan)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
      add_subdirectory(${backend})
    endif()
  endforeach()
else()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cortexm/CMakeLists.txt)
    add_subdirectory(cortexm)
  endif()
endif()
