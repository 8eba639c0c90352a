# SPDX-License-Identifier: MIT
# The default configure refuses a tree that would lose a test group to a missing dependency,
# naming the Debian package; -DFELIS_REQUIRE_ALL=OFF builds without it and says so. MuJoCo
# stands in for every felis_require() (CMAKE_DISABLE_FIND_PACKAGE_mujoco hides it).
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK} -G Ninja -DFELIS_TARGET=host
                        -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "configure without MuJoCo succeeded: its tests would vanish unnoticed")
endif()
foreach(text "libmujoco-dev" "-DFELIS_REQUIRE_ALL=OFF")
  string(FIND "${err}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "configure without MuJoCo fails without naming ${text}:\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK} -DFELIS_REQUIRE_ALL=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${err}" "leaving out the MuJoCo cross-engine tests" at)
if(NOT rc EQUAL 0 OR at EQUAL -1)
  message(FATAL_ERROR "FELIS_REQUIRE_ALL=OFF without MuJoCo: exit ${rc}, expected success with a "
                      "warning:\n${err}")
endif()
file(REMOVE_RECURSE ${WORK})
