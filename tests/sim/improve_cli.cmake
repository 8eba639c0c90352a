# SPDX-License-Identifier: MIT
# felis improve: bad input fails with a clear message and writes nothing; the result does not
# depend on the thread count; an interrupted run (here in the middle of an iteration, so the
# checkpoint carries rollout samples) resumed gives the same table and drops as an uninterrupted
# one; a finished run extends to more iterations.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

expect_fail("none.qtab: cannot read policy file: No such file" improve --policy ${WORK}/none.qtab
            --out ${WORK}/e1)
file(WRITE ${WORK}/corrupt.qtab "FQTB garbage")
expect_fail("refused policy table" improve --policy ${WORK}/corrupt.qtab --out ${WORK}/e2)
expect_fail("--drops" improve --drops 0)
expect_fail("--margin" improve --margin -1)
expect_fail("no improve checkpoint" improve --resume ${WORK}/e3)
file(WRITE ${WORK}/file "x")
expect_fail("not a directory" improve --drops 1 --out ${WORK}/file)
foreach(d e1 e2)
  if(EXISTS ${WORK}/${d})
    message(FATAL_ERROR "a refused run created ${WORK}/${d}")
  endif()
endforeach()

set(args improve --policy extended --drops 2 --iterations 2 --seed 3)
run(${FELIS} ${args} --threads 2 --out ${WORK}/a)
# One thread flies one drop a round: the interrupt lands in iteration 1's first drop, and the
# checkpoint holds that drop's samples; the resumed run finishes iteration 1 and runs 2.
run_interrupted(2 err ${args} --threads 1 --checkpoint-every 0.1 --out ${WORK}/b)
string(FIND "${err}" "iteration 1, drop 1: checkpoint saved" mid)
string(FIND "${err}" "felis improve --resume" hint)
if(mid EQUAL -1 OR hint EQUAL -1)
  message(FATAL_ERROR "interrupted improve does not say where it stopped and how to resume: ${err}")
endif()
# A checkpoint whose parts disagree, or that is not one, is refused with the file named.
file(COPY ${WORK}/b/ DESTINATION ${WORK}/c)
file(COPY_FILE ${POLICIES}/paper.qtab ${WORK}/c/base.qtab)
expect_fail("base.qtab does not match the checkpoint" improve --resume ${WORK}/c)
file(WRITE ${WORK}/c/improve.json "{\"format\": \"felis-improve-1\"")
expect_fail("improve.json: not a felis improve checkpoint" improve --resume ${WORK}/c)
# Run `dir` must have written the same table and drops as the uninterrupted run `a`.
function(expect_same_as_a dir what)
  foreach(f policy.qtab improve.csv)
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/a/${f} ${WORK}/${dir}/${f}
                    RESULT_VARIABLE same)
    if(NOT same EQUAL 0)
      message(FATAL_ERROR "${what} differs from the uninterrupted run in ${f}")
    endif()
  endforeach()
endfunction()
run(${FELIS} improve --resume ${WORK}/b --threads 2)
expect_same_as_a(b "resumed improve (1 thread, then 2)")
# A finished run extends with --resume --iterations: one iteration, then a second, is the
# two-iteration run. A checkpoint past the total asked for is refused and left as it was.
run(${FELIS} improve --policy extended --drops 2 --iterations 1 --seed 3 --out ${WORK}/d)
run(${FELIS} improve --resume ${WORK}/d --iterations 2)
expect_same_as_a(d "a finished 1-iteration run extended to 2")
expect_fail("finished 2 iterations, more than --iterations 1"
            improve --resume ${WORK}/d --iterations 1)
expect_same_as_a(d "a refused resume")
# A new run into a directory that holds one is refused (unless --force); --resume refuses the
# options that would change the run (only --iterations, --threads, --checkpoint-every change).
expect_fail("${WORK}/d already holds a run" ${args} --out ${WORK}/d)
expect_fail("--drops 3 (the run has 2); --seed 4 (the run has 3)"
            improve --resume ${WORK}/d --drops 3 --seed 4)
expect_fail("--policy paper (the run has extended)" improve --resume ${WORK}/d --policy paper)
expect_fail("--margin 5 (the run has 3)" improve --resume ${WORK}/d --margin 5)
expect_fail("--no-mirror (the run has the mirror on)" improve --resume ${WORK}/d --no-mirror)
expect_fail("--out excludes --resume" improve --resume ${WORK}/d --out ${WORK}/x)
expect_same_as_a(d "a resume refused for its options")
# A run killed (SIGKILL: no chance to save) before its first interval's checkpoint left one,
# written at the start, that a resumed run continues from.
execute_process(COMMAND timeout -s KILL 1 ${FELIS} ${args} --threads 1 --checkpoint-every 3600
                        --out ${WORK}/k RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc MATCHES "^(137|.*[Kk]illed.*)$")  # timeout kills its own process group too
  message(FATAL_ERROR "the run to kill ended by itself (exit ${rc}) before 1 s:\n${err}")
endif()
run_interrupted(2 err improve --resume ${WORK}/k --threads 1)
string(FIND "${err}" "resuming ${WORK}/k at iteration 1, drop 0 of 2" resumed)
if(resumed EQUAL -1)
  message(FATAL_ERROR "the killed run did not resume from its start:\n${err}")
endif()
file(STRINGS ${WORK}/a/improve.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 5)
  message(FATAL_ERROR "improve.csv has ${n} lines, expected a header and 2 x 2 drops")
endif()
