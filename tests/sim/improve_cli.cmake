# SPDX-License-Identifier: MIT
# felis improve: bad input fails with a clear message and writes nothing; the result does not
# depend on the thread count; an interrupted run (here in the middle of an iteration, so the
# checkpoint carries rollout samples) resumed gives the same table and drops as an uninterrupted
# one; a finished run extends to more iterations.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

expect_fail("cannot open policy file" improve --policy ${WORK}/none.qtab --out ${WORK}/e1)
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
file(STRINGS ${WORK}/a/improve.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 5)
  message(FATAL_ERROR "improve.csv has ${n} lines, expected a header and 2 x 2 drops")
endif()
