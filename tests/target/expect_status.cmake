# SPDX-License-Identifier: MIT
# cmake -DEXPECT=<status> -DCMD=<cmd;args> [-DOUTPUT_MATCH=<regex>] -P expect_status.cmake
# Runs CMD and fails unless it exits with exactly EXPECT (and, if given, its output matches
# OUTPUT_MATCH). Used for the harness/gate self-tests, whose correct outcome is a failure.
execute_process(COMMAND ${CMD} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 120)
message("${out}${err}")
if(NOT "${status}" STREQUAL "${EXPECT}")
  message(FATAL_ERROR "expected exit status ${EXPECT}, got '${status}'")
endif()
if(DEFINED OUTPUT_MATCH AND NOT "${out}${err}" MATCHES "${OUTPUT_MATCH}")
  message(FATAL_ERROR "output does not match '${OUTPUT_MATCH}'")
endif()
