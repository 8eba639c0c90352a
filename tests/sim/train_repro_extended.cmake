# SPDX-License-Identifier: MIT
# The committed extended-mode run (config/policies/README.md gives its command) is too long for
# CI (8 min on 2 cores), so this starts that exact command, interrupts it after a few seconds
# (the saved checkpoint holds every finished episode) and checks that the episodes it got
# through are, line for line, the first episodes of the committed extended-learning.csv: the
# same starts, robots, explorations and landings, bit for bit.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
run_interrupted(6 err train --mode extended --mirror --episodes 20000 --seed 1 --alpha 0.1 --gamma 1.0
                --lambda 0.8 --expected --epsilon-start 0.1 --epsilon-end 0 --q-init 1.4 --threads 2
                --out ${WORK})
expect_csv_head(${WORK}/learning.csv ${POLICIES}/extended-learning.csv 21 episode episodes)
message(STATUS "the first ${episodes} episodes equal the committed extended run's")
