# SPDX-License-Identifier: MIT
# felis train --mode paper with every default reproduces config/policies/paper.qtab and its
# learning curve bit for bit.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${FELIS} train --mode paper --out ${WORK} RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "felis train --mode paper: exit ${rc}\n${err}")
endif()
foreach(pair "policy.qtab;paper.qtab" "learning.csv;paper-learning.csv")
  list(GET pair 0 got)
  list(GET pair 1 want)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/${got} ${POLICIES}/${want}
                  RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "felis train --mode paper no longer reproduces ${POLICIES}/${want}")
  endif()
endforeach()
