# SPDX-License-Identifier: MIT
# The committed extended policy flies the README's reported set as the README says: random:50
# (seed 1), IMU noise on, 10 % randomization, no bound search. The run is deterministic; measured
# on this build: 49 of 50 on their feet, all 49 under 20 deg tilt (the 50th lands off its feet at
# 57 deg), median tilt 8.19 deg, p95 16.17 deg. The margins allow a different compiler, libm or
# Bullet build to move a landing a little, not for the policy to get worse: one case of the 49
# may flip (none lies near the 30 deg on-feet edge; the next worst lands at about 16 deg), the
# median may move 0.25 deg (its neighbours are that close) and the p95 1 deg.
execute_process(COMMAND ${FELIS} eval --policy extended --initial random:50 --randomize 10 --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "felis eval: exit ${rc}\n${err}")
endif()
string(JSON n GET "${out}" summary n)
string(JSON median GET "${out}" summary median_tilt_deg)
string(JSON p95 GET "${out}" summary p95_tilt_deg)
string(JSON not_landed GET "${out}" summary not_landed)
set(on_feet 0)
set(under_20 0)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last})
  string(JSON feet GET "${out}" cases ${i} on_feet)
  string(JSON tilt GET "${out}" cases ${i} tilt_deg)
  if(feet)
    math(EXPR on_feet "${on_feet} + 1")
    if(tilt LESS 20)
      math(EXPR under_20 "${under_20} + 1")
    endif()
  endif()
endforeach()
message(STATUS "random:50: ${on_feet} on their feet, ${under_20} under 20 deg, median tilt "
               "${median} deg, p95 ${p95} deg, ${not_landed} never landed")
if(NOT n EQUAL 50 OR NOT not_landed EQUAL 0 OR on_feet LESS 48 OR under_20 LESS 48
   OR median LESS 7.94 OR median GREATER 8.44 OR p95 LESS 15.17 OR p95 GREATER 17.17)
  message(FATAL_ERROR "the extended policy no longer flies random:50 as the README states "
                      "(49 of 50 on their feet, all under 20 deg, median 8.19 deg, p95 16.2 deg)")
endif()
