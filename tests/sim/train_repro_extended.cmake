# SPDX-License-Identifier: MIT
# The committed extended-mode run (config/policies/README.md gives its command) is too long for
# CI (8 min on 2 cores), so this starts that exact command, interrupts it after a few seconds
# (the saved checkpoint holds every finished episode) and checks that the episodes it got
# through are, line for line, the first episodes of the committed extended-learning.csv: the
# same starts, robots, explorations and landings, bit for bit.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND timeout --preserve-status -s INT 6 ${FELIS} train --mode extended --mirror
                        --episodes 20000 --seed 1 --alpha 0.1 --gamma 1.0 --lambda 0.8 --expected
                        --epsilon-start 0.1 --epsilon-end 0 --q-init 1.4 --threads 2 --out ${WORK}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "interrupted extended training should exit 130, got ${rc}: ${err}")
endif()
file(STRINGS ${WORK}/learning.csv got)
file(STRINGS ${POLICIES}/extended-learning.csv want)
list(LENGTH got n)
if(n LESS 21)
  message(FATAL_ERROR "only ${n} lines of learning.csv in 6 s: too few to compare")
endif()
list(SUBLIST want 0 ${n} want_head)
if(NOT got STREQUAL want_head)
  foreach(i RANGE 1 ${n})
    list(GET got ${i} g)
    list(GET want ${i} w)
    if(NOT g STREQUAL w)
      math(EXPR episode "${i} - 1")
      message(FATAL_ERROR "episode ${episode} differs from the committed run:\n got  ${g}\n want ${w}")
    endif()
  endforeach()
endif()
math(EXPR episodes "${n} - 1")
message(STATUS "the first ${episodes} episodes equal the committed extended run's")
