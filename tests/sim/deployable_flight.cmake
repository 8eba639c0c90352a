# SPDX-License-Identifier: MIT
# A deployable table flies as the Q-value table it was exported from: felis eval and felis drop
# print the same JSON, byte for byte, for the committed pairs config/policies/NAME.qtab and
# NAME.fpol. Neither JSON names the policy file today; a top-level "policy" or "policy_origin"
# key would be removed before comparing, so only what was flown is compared.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

# felis ARGN's stdout (must exit 0, or 2 for a drop that never lands) into out_var.
function(felis_json out_var)
  execute_process(COMMAND ${FELIS} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "felis ${ARGN}: exit ${rc}\n${err}")
  endif()
  foreach(key policy policy_origin)
    string(JSON type ERROR_VARIABLE absent TYPE "${out}" ${key})
    if(NOT absent)  # only then re-serialized: otherwise the bytes as printed are compared
      string(JSON out REMOVE "${out}" ${key})
    endif()
  endforeach()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

function(expect_same what a b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${what}: the deployable table flew differently\n Q values: ${a}\n "
                        "deployable: ${b}")
  endif()
endfunction()

# The comparison can fail: two different tables fly the same cases differently.
felis_json(q eval --policy ${POLICIES}/paper.qtab --initial random:5 --randomize 10 --json)
felis_json(d eval --policy ${POLICIES}/extended.fpol --initial random:5 --randomize 10 --json)
if(q STREQUAL d)
  message(FATAL_ERROR "paper.qtab and extended.fpol flew alike: the comparison cannot tell")
endif()

foreach(name extended paper)
  felis_json(q eval --policy ${POLICIES}/${name}.qtab --initial random:5 --randomize 10 --json)
  felis_json(d eval --policy ${POLICIES}/${name}.fpol --initial random:5 --randomize 10 --json)
  string(JSON n GET "${q}" summary n)
  if(NOT n EQUAL 5)
    message(FATAL_ERROR "felis eval: ${n} cases, expected 5: ${q}")
  endif()
  expect_same("eval ${name}" "${q}" "${d}")
  foreach(start "--psi0;180" "--psi0;90;--theta0;10")
    felis_json(q drop --policy ${POLICIES}/${name}.qtab ${start} --json)
    felis_json(d drop --policy ${POLICIES}/${name}.fpol ${start} --json)
    expect_same("drop ${name} ${start}" "${q}" "${d}")
  endforeach()
endforeach()
