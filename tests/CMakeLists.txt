# SPDX-License-Identifier: MIT
# Each folder is one concern's tests; folders that need the host (Bullet, GoogleTest) are only
# added to host builds, target tests only to cross builds.
if(FELIS_TARGET STREQUAL "host")
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(dir firmware sim can hil pil tools mpi)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
else()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/target/CMakeLists.txt)
    add_subdirectory(target)
  endif()
endif()
