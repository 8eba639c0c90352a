# SPDX-License-Identifier: MIT
# The committed extended policy is felis improve's two iterations of 400 drops from the committed
# Sarsa table (config/policies/README.md gives the command): about 80 min on 2 cores, too long
# for CI. This starts that exact command, interrupts it after a few seconds (it stops after the
# round under way, 2 drops on 2 threads, and saves) and checks that the drops it finished are,
# line for line, the first drops of the committed extended-improve.csv: the same starts, robots
# and landings. improve_repro_iteration2.cmake does the same for the second iteration.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND timeout --preserve-status -s INT 3 ${FELIS} improve
                        --policy ${POLICIES}/extended-sarsa.qtab --drops 400 --iterations 2 --seed 900
                        --margin 2 --min-samples 6 --threads 2 --out ${WORK}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "interrupted improve should exit 130, got ${rc}: ${err}")
endif()
expect_csv_head(${WORK}/improve.csv ${POLICIES}/extended-improve.csv 3 drop drops)
message(STATUS "the first ${drops} drops equal the committed improve run's")
