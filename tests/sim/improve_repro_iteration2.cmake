# SPDX-License-Identifier: MIT
# The committed extended policy is the second iteration of felis improve's run; its first
# iteration's table is config/policies/extended-improve1.qtab. This rebuilds the checkpoint that
# run held when its first iteration had finished (that table as base.qtab, the 400 drops of
# iteration 0 of extended-improve.csv as its history), resumes it for a few seconds and checks
# that every drop it flew is, line for line, the committed csv's next row: iteration 2 starts
# from the committed first-iteration table, with the same starts, robots and landings.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(base ${POLICIES}/extended-improve1.qtab)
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

# csv: iteration,drop,psi0_deg,theta0_deg,landed,on_feet,psi_deg,theta_deg,tilt_deg
file(STRINGS ${POLICIES}/extended-improve.csv rows)
set(history "")
set(n 0)
foreach(row IN LISTS rows)
  string(REPLACE "," ";" f "${row}")
  list(GET f 0 iteration)
  if(NOT iteration STREQUAL "0")
    continue()
  endif()
  list(GET f 2 3 4 5 6 7 8 v)
  list(TRANSFORM v REPLACE "^1$" "true" AT 2 3)
  list(TRANSFORM v REPLACE "^0$" "false" AT 2 3)
  list(JOIN v "," drop)
  string(APPEND history "[${drop}],")
  math(EXPR n "${n} + 1")
endforeach()
if(NOT n EQUAL 400)
  message(FATAL_ERROR "extended-improve.csv has ${n} drops in iteration 0, expected 400")
endif()
string(REGEX REPLACE ",$" "" history "${history}")
# The committed command's settings (config/policies/README.md); iteration 1 changed 56 of the
# 276 states it sampled.
file(WRITE ${WORK}/improve.json
     "{\"format\":\"felis-improve-1\",\"seed\":900,\"drops\":400,\"iterations\":2,"
     "\"min_samples\":6,\"margin_deg\":2.0,\"mirror\":true,\"sensor_noise\":true,"
     "\"source\":\"config/policies/extended-sarsa.qtab\",\"iteration\":1,"
     "\"base_crc32\":${crc},\"stats\":[[276,56]],\"history\":[${history}],\"current\":[]}\n")

execute_process(COMMAND timeout --preserve-status -s INT 3 ${FELIS} improve --resume ${WORK}
                        --threads 2
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "interrupted improve should exit 130, got ${rc}: ${err}")
endif()
expect_csv_head(${WORK}/improve.csv ${POLICIES}/extended-improve.csv 403 row rows)
math(EXPR fresh "${rows} - 400")
message(STATUS "the first ${fresh} drops of iteration 2 equal the committed improve run's")
