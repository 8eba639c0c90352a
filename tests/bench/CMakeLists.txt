# SPDX-License-Identifier: MIT
# Benchmarks: built, never pass/fail; each concern has its own folder.
find_package(benchmark REQUIRED)
foreach(dir firmware sim can mpi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
