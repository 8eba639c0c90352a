# SPDX-License-Identifier: MIT
# The committed extended policy is felis improve's three iterations of 400 drops from the committed
# Sarsa table (config/policies/README.md gives the command): about 2 h on 2 cores, too long
# for CI. This starts that exact command, interrupts it after a few seconds (it stops after the
# round under way, 2 drops on 2 threads, and saves) and checks that the drops it finished are,
# line for line, the first drops of the committed extended-improve.csv: the same starts, robots
# and landings. improve_repro_iteration.cmake does the same for the later iterations.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
run_interrupted(3 err improve --policy ${POLICIES}/extended-sarsa.qtab --drops 400 --iterations 3
                --seed 900 --margin 2 --min-samples 6 --threads 2 --out ${WORK})
expect_csv_head(${WORK}/improve.csv ${POLICIES}/extended-improve.csv 3 drop drops)
message(STATUS "the first ${drops} drops equal the committed improve run's")
