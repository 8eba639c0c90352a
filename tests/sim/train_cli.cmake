# SPDX-License-Identifier: MIT
# felis train: reproduces the committed short run bit for bit, and an interrupted run resumed
# gives the same table as an uninterrupted one.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
run(${FELIS} train --mode paper --episodes 16 --seed 7 --threads 2 --out ${WORK}/a)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/a/policy.qtab ${GOLDEN}
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "training with seed 7 no longer reproduces ${GOLDEN}")
endif()
# Interrupt with SIGINT after the first checkpoint, then resume.
execute_process(COMMAND timeout --preserve-status -s INT 1.0 ${FELIS} train --mode paper --episodes 60 --seed 9
                --threads 2 --checkpoint-every 0.2 --out ${WORK}/b RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "interrupted training should exit 130, got ${rc}: ${err}")
endif()
string(FIND "${err}" "--resume" hint)
if(hint EQUAL -1)
  message(FATAL_ERROR "interrupted training does not say how to resume: ${err}")
endif()
run(${FELIS} train --mode paper --resume ${WORK}/b --threads 1)
run(${FELIS} train --mode paper --episodes 60 --seed 9 --threads 2 --out ${WORK}/c)
foreach(f policy.qtab learning.csv q.f64)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/b/${f} ${WORK}/c/${f}
                  RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "resumed run differs from the uninterrupted one in ${f}")
  endif()
endforeach()
# The same for an extended run that learns from mirror images too: the checkpoint keeps
# --mirror and --reward (and the rest of the recipe), and the mirror changes what is learnt.
set(ext --mode extended --episodes 200 --seed 3 --alpha 0.2 --lambda 0.8 --expected
    --epsilon-start 0.1 --q-init 1.4 --reward excess-tilt)
execute_process(COMMAND timeout --preserve-status -s INT 1.0 ${FELIS} train ${ext} --mirror
                --threads 2 --checkpoint-every 0.2 --out ${WORK}/m1 RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "interrupted extended training should exit 130, got ${rc}: ${err}")
endif()
run(${FELIS} train --mode extended --resume ${WORK}/m1 --threads 1)
run(${FELIS} train ${ext} --mirror --threads 2 --out ${WORK}/m2)
run(${FELIS} train ${ext} --threads 2 --out ${WORK}/m3)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/m1/q.f64 ${WORK}/m2/q.f64
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "resumed --mirror run differs from the uninterrupted one")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/m2/q.f64 ${WORK}/m3/q.f64
                RESULT_VARIABLE same)
if(same EQUAL 0)
  message(FATAL_ERROR "--mirror made no difference to the learnt table")
endif()
# Bad input: clear errors.
execute_process(COMMAND ${FELIS} train --resume ${WORK}/nothing RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "no checkpoint")
  message(FATAL_ERROR "resume from an empty dir: ${rc} ${err}")
endif()
file(WRITE ${WORK}/file "x")
execute_process(COMMAND ${FELIS} train --episodes 4 --out ${WORK}/file RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "not a directory")
  message(FATAL_ERROR "--out onto a file: ${rc} ${err}")
endif()
file(WRITE ${WORK}/c/checkpoint.json "{ broken")
execute_process(COMMAND ${FELIS} train --resume ${WORK}/c RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "not a felis checkpoint")
  message(FATAL_ERROR "corrupt checkpoint: ${rc} ${err}")
endif()
file(WRITE ${WORK}/corrupt.qtab "FQTB garbage")
execute_process(COMMAND ${FELIS} drop --policy ${WORK}/corrupt.qtab RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "refused policy table")
  message(FATAL_ERROR "corrupt policy: ${rc} ${err}")
endif()
run(${FELIS} drop --policy paper --json)
run(${FELIS} eval --policy paper --initial random:4 --json)
execute_process(COMMAND ${FELIS} train --prior-action 25 --episodes 1 --out ${WORK}/p RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--prior-action: 25")
  message(FATAL_ERROR "--prior-action out of range: ${rc} ${err}")
endif()
# eval --bound: each case gets its physical bound; from upside down the search finds a landing
# within a few degrees (DESIGN.md section 6 measured 0.3 deg in an independent MuJoCo model).
file(WRITE ${WORK}/upside_down.txt "# psi_deg,theta_deg\n180,0\n")
execute_process(COMMAND ${FELIS} eval --policy paper --initial ${WORK}/upside_down.txt --bound --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "eval --bound: ${rc} ${err}")
endif()
string(JSON bound GET "${out}" cases 0 bound_tilt_deg)
string(JSON tilt GET "${out}" cases 0 tilt_deg)
string(JSON gap GET "${out}" summary median_gap_deg)
if(bound GREATER 5.0)
  message(FATAL_ERROR "bound from (180, 0) is ${bound} deg, expected < 5")
endif()
execute_process(COMMAND python3 -c "import sys; t,b,g=map(float,sys.argv[1:]); sys.exit(0 if abs((t-b)-g)<1e-9 else 1)"
                ${tilt} ${bound} ${gap} RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "median_gap_deg ${gap} is not tilt ${tilt} - bound ${bound}")
endif()
# --bound-seed: another policy's actions seed the search, so the bound is at least as good as
# that policy. From (90, 0) the paper policy falls on its side and a beam of 1 without refinement
# finds about 19 deg; the extended policy lands at about 6 deg, and its actions replayed open
# loop in the same robot land within a degree or two of that. The option repeats: extended is
# the second --bound-seed here, so the bound drops only if the second one counts.
file(WRITE ${WORK}/side.txt "90,0\n")
foreach(variant plain seeded)
  set(extra "")
  if(variant STREQUAL "seeded")
    set(extra --bound-seed paper --bound-seed extended)
  endif()
  execute_process(COMMAND ${FELIS} eval --policy paper --initial ${WORK}/side.txt --bound --refine 0
                          --json ${extra} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "eval --bound ${extra}: ${rc} ${err}")
  endif()
  string(JSON bound_${variant} GET "${out}" cases 0 bound_tilt_deg)
endforeach()
execute_process(COMMAND ${FELIS} eval --policy extended --initial ${WORK}/side.txt --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
string(JSON ext_tilt GET "${out}" cases 0 tilt_deg)
execute_process(COMMAND python3 -c "import sys; p,s,e=map(float,sys.argv[1:]); sys.exit(0 if s < p - 5 and s < e + 3 else 1)"
                ${bound_plain} ${bound_seeded} ${ext_tilt} RESULT_VARIABLE ok)
if(NOT ok EQUAL 0)
  message(FATAL_ERROR "bound ${bound_plain} deg, seeded with extended ${bound_seeded} deg, extended flies ${ext_tilt} deg")
endif()
execute_process(COMMAND ${FELIS} eval --bound-seed paper --initial random:2 RESULT_VARIABLE rc
                ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--bound-seed needs --bound")
  message(FATAL_ERROR "--bound-seed without --bound: ${rc} ${err}")
endif()
execute_process(COMMAND ${FELIS} eval --bound --bound-seed paper --bound-seed ${WORK}/corrupt.qtab
                        --initial ${WORK}/side.txt
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "corrupt.qtab")
  message(FATAL_ERROR "--bound-seed with a corrupt table: ${rc} ${err}")
endif()
