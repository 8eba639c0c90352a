# SPDX-License-Identifier: MIT
# Shared by the command-line test scripts (cmake -P): include() it, FELIS names the binary.

# felis ARGN must fail (exit != 0) with expected_text in its output.
function(expect_fail expected_text)
  execute_process(COMMAND ${FELIS} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "felis ${ARGN}: exit 0, expected failure")
  endif()
  string(FIND "${out}${err}" "${expected_text}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "felis ${ARGN}: message lacks '${expected_text}':\n${out}${err}")
  endif()
endfunction()

# The command ARGN must succeed.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit ${rc}\n${out}${err}")
  endif()
endfunction()

# felis ARGN, sent SIGINT after `seconds`, must exit 130 as an interrupted run does (having
# saved its checkpoint); err_out receives its stderr (progress lines and the resume hint).
function(run_interrupted seconds err_out)
  execute_process(COMMAND timeout --preserve-status -s INT ${seconds} ${FELIS} ${ARGN}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 130)
    message(FATAL_ERROR "felis ${ARGN}, interrupted after ${seconds} s: exit ${rc}, expected 130\n${err}")
  endif()
  set(${err_out} "${err}" PARENT_SCOPE)
endfunction()

# Every line of the CSV `got` (header included, at least min_lines) must equal the same line of
# the committed CSV `want`: an interrupted rerun of a committed run reproduces its start. Row i
# is named `unit` i - 1 in the message; n_out receives the data rows compared.
function(expect_csv_head got want min_lines unit n_out)
  file(STRINGS ${got} got_lines)
  file(STRINGS ${want} want_lines)
  list(LENGTH got_lines n)
  if(n LESS ${min_lines})
    message(FATAL_ERROR "only ${n} lines of ${got}: too few to compare")
  endif()
  list(SUBLIST want_lines 0 ${n} want_head)
  if(NOT got_lines STREQUAL want_head)
    math(EXPR last "${n} - 1")
    foreach(i RANGE 0 ${last})
      list(GET got_lines ${i} g)
      list(GET want_head ${i} w)
      if(NOT g STREQUAL w)
        math(EXPR row "${i} - 1")
        message(FATAL_ERROR "${unit} ${row} differs from the committed run:\n got  ${g}\n want ${w}")
      endif()
    endforeach()
  endif()
  math(EXPR rows "${n} - 1")
  set(${n_out} ${rows} PARENT_SCOPE)
endfunction()
