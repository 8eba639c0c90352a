# SPDX-License-Identifier: MIT
# The committed extended policy is felis improve's three iterations of 400 drops from the
# committed Sarsa table (config/policies/README.md gives the command): about 2 h on 2 cores, too
# long for CI. This starts that exact command, interrupts it after a few seconds (it stops after
# the round under way, 2 drops on 2 threads, and saves) and checks that the drops it finished
# are, line for line, the first drops of the committed extended-improve.csv: the same starts,
# robots and landings.
# For ITERATION k >= 2 it then turns that checkpoint into the one the run held when iteration
# k - 1 had finished (config/policies/extended-improve<k-1>.qtab as base.qtab, the csv's drops of
# the iterations before as its history, STATS the [sampled, changed] state counts those
# iterations printed), resumes it through --resume for a few seconds and checks its drops against
# the csv's next rows: iteration k starts from the committed table of iteration k - 1.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
run_interrupted(3 err improve --policy ${POLICIES}/extended-sarsa.qtab --drops 400 --iterations 3
                --seed 900 --margin 2 --min-samples 6 --threads 2 --out ${WORK})
expect_csv_head(${WORK}/improve.csv ${POLICIES}/extended-improve.csv 3 drop drops)
message(STATUS "the first ${drops} drops equal the committed improve run's")
if(ITERATION EQUAL 1)
  return()
endif()

math(EXPR done "${ITERATION} - 1")
set(base ${POLICIES}/extended-improve${done}.qtab)
file(COPY_FILE ${base} ${WORK}/base.qtab)
# The table's identity in the checkpoint: the little-endian CRC-32 its last 4 bytes hold.
file(SIZE ${base} size)
math(EXPR crc_at "${size} - 4")
file(READ ${base} crc_hex OFFSET ${crc_at} LIMIT 4 HEX)
set(crc_be "")
foreach(i 6 4 2 0)
  string(SUBSTRING "${crc_hex}" ${i} 2 byte)
  string(APPEND crc_be "${byte}")
endforeach()
math(EXPR crc "0x${crc_be}" OUTPUT_FORMAT DECIMAL)

# csv: iteration,drop,psi0_deg,theta0_deg,landed,on_feet,psi_deg,theta_deg,tilt_deg, iteration
# counted from 0; the checkpoint's history holds [psi0_deg, ..., tilt_deg] with JSON booleans.
file(STRINGS ${POLICIES}/extended-improve.csv rows)
set(history "")
set(n 0)
foreach(row IN LISTS rows)
  string(REPLACE "," ";" f "${row}")
  list(GET f 0 iteration)
  if(NOT iteration MATCHES "^[0-9]+$" OR NOT iteration LESS done)
    continue()
  endif()
  list(GET f 2 3 4 5 6 7 8 v)
  list(TRANSFORM v REPLACE "^1$" "true" AT 2 3)
  list(TRANSFORM v REPLACE "^0$" "false" AT 2 3)
  list(JOIN v "," drop)
  string(APPEND history "[${drop}],")
  math(EXPR n "${n} + 1")
endforeach()
math(EXPR want "400 * ${done}")
if(NOT n EQUAL want)
  message(FATAL_ERROR "extended-improve.csv has ${n} drops before iteration ${ITERATION}, expected ${want}")
endif()
string(REGEX REPLACE ",$" "" history "${history}")

# The settings stay the ones the committed command wrote; only the progress changes.
file(READ ${WORK}/improve.json json)
string(JSON json SET "${json}" iteration ${done})
string(JSON json SET "${json}" base_crc32 ${crc})
string(JSON json SET "${json}" stats "[${STATS}]")
string(JSON json SET "${json}" history "[${history}]")
string(JSON json SET "${json}" current "[]")
file(WRITE ${WORK}/improve.json "${json}")
# The resumed run rewrites improve.csv from the history: the committed rows, then its own.
run_interrupted(3 err improve --resume ${WORK} --threads 2)
math(EXPR min_lines "${want} + 3")
expect_csv_head(${WORK}/improve.csv ${POLICIES}/extended-improve.csv ${min_lines} row rows)
math(EXPR fresh "${rows} - ${want}")
message(STATUS "the first ${fresh} drops of iteration ${ITERATION} equal the committed improve run's")
