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
run_interrupted(1.0 err train --mode paper --episodes 60 --seed 9 --threads 2 --checkpoint-every 0.2
                --out ${WORK}/b)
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
run_interrupted(1.0 err train ${ext} --mirror --threads 2 --checkpoint-every 0.2 --out ${WORK}/m1)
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
# A run killed before its first interval's checkpoint (here: SIGKILL, no chance to save) still
# left one, written at the start: it resumes to the uninterrupted run's result.
execute_process(COMMAND timeout -s KILL 1 ${FELIS} train --mode paper --episodes 60 --seed 9
                        --threads 1 --checkpoint-every 3600 --out ${WORK}/k
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc MATCHES "^(137|.*[Kk]illed.*)$")  # timeout kills its own process group too
  message(FATAL_ERROR "the run to kill ended by itself (exit ${rc}) before 1 s:\n${err}")
endif()
run(${FELIS} train --resume ${WORK}/k --threads 2)
foreach(f policy.qtab learning.csv q.f64)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/k/${f} ${WORK}/c/${f}
                  RESULT_VARIABLE same)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "a run killed before its first checkpoint, resumed, differs in ${f}")
  endif()
endforeach()
# A new run into a directory that holds one is refused, and --force starts it afresh.
expect_fail("${WORK}/k already holds a run (checkpoint.json, q.f64, learning.csv, policy.qtab)"
            train --mode paper --episodes 16 --seed 7 --out ${WORK}/k)
run(${FELIS} train --mode paper --episodes 16 --seed 7 --threads 2 --out ${WORK}/k --force)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/k/policy.qtab ${GOLDEN}
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "train --force into a used directory did not start afresh")
endif()
# --resume continues the checkpoint's run: options that would change it are refused, named
# (given as they are, or leaving --mode out, is fine; --threads and --checkpoint-every change).
expect_fail("--episodes 300 (the run has 16)" train --resume ${WORK}/k --episodes 300)
expect_fail("--seed 8 (the run has 7); --alpha 0.5 (the run has 1)"
            train --resume ${WORK}/k --seed 8 --alpha 0.5)
expect_fail("--mode extended (the run has paper)" train --mode extended --resume ${WORK}/k)
expect_fail("--noise on (the run has off)" train --resume ${WORK}/k --noise on)
expect_fail("--mirror (the run has it off)" train --resume ${WORK}/k --mirror)
expect_fail("--out excludes --resume" train --resume ${WORK}/k --out ${WORK}/x)
expect_fail("--force excludes --resume" train --resume ${WORK}/k --force)
run(${FELIS} train --resume ${WORK}/k --seed 7 --episodes 16 --mode paper --threads 1
    --checkpoint-every 5)
# Bad input: clear errors.
expect_fail("no checkpoint" train --resume ${WORK}/nothing)
file(WRITE ${WORK}/file "x")
expect_fail("not a directory" train --episodes 4 --out ${WORK}/file)
file(WRITE ${WORK}/c/checkpoint.json "{ broken")
expect_fail("not a felis checkpoint" train --resume ${WORK}/c)
file(WRITE ${WORK}/corrupt.qtab "FQTB garbage")
expect_fail("refused policy table" drop --policy ${WORK}/corrupt.qtab)
run(${FELIS} drop --policy paper --json)
run(${FELIS} eval --policy paper --initial random:4 --json)
expect_fail("--prior-action: 25" train --prior-action 25 --episodes 1 --out ${WORK}/p)
# eval --bound: each case gets its physical bound; from upside down the search finds a landing
# within a few degrees (docs/design.md, "What the physics allows": 0.3 deg in an independent MuJoCo model).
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
expect_fail("--bound-seed needs --bound" eval --bound-seed paper --initial random:2)
expect_fail("corrupt.qtab" eval --bound --bound-seed paper --bound-seed ${WORK}/corrupt.qtab
            --initial ${WORK}/side.txt)
