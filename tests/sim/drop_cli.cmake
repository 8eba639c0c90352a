# SPDX-License-Identifier: MIT
# felis drop: good input works and prints the JSON keys; bad input fails with a clear message.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(MAKE_DIRECTORY ${WORK})

execute_process(COMMAND ${FELIS} drop --json RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "felis drop --json failed: ${rc}")
endif()
foreach(key landed on_feet fall_time_s psi_deg theta_deg tilt_deg angmom_drift)
  string(JSON value ERROR_VARIABLE jerr GET "${out}" ${key})
  if(jerr)
    message(FATAL_ERROR "felis drop --json lacks ${key}: ${out}")
  endif()
endforeach()

expect_fail("out of range" drop --actions 3,25)
expect_fail("not an action index" drop --actions 3,x)
expect_fail("--psi0" drop --psi0 500)
expect_fail("drop.physics_dt_s" drop --dt 0.01)
expect_fail("drop.gravity_m_s2" drop --gravity 1000)
expect_fail("cannot write trace" drop --trace /nonexistent/dir/t.csv)
expect_fail("/nonexistent/robot.json: cannot read robot parameter file: No such file"
            --robot /nonexistent/robot.json drop)
file(WRITE ${WORK}/bad.json "{\"body\": {}}")
expect_fail("body.length_m" --robot ${WORK}/bad.json drop)
expect_fail("bogus" drop --bogus)
