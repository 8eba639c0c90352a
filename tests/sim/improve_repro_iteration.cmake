# SPDX-License-Identifier: MIT
# The committed extended policy is the last iteration of felis improve's run; the table each
# earlier iteration k made is config/policies/extended-improve<k>.qtab. For ITERATION k >= 2 this
# rebuilds the checkpoint that run held when iteration k - 1 had finished (that table as
# base.qtab, the drops of iterations 1 .. k - 1 of extended-improve.csv as its history, STATS the
# [sampled, changed] state counts those iterations printed), resumes it for a few seconds and
# checks that every drop it flew is, line for line, the committed csv's next row: iteration k
# starts from the committed table of iteration k - 1, with the same starts, robots and landings.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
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

# csv: iteration,drop,psi0_deg,theta0_deg,landed,on_feet,psi_deg,theta_deg,tilt_deg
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
# The committed command's settings (config/policies/README.md): if the recipe changes, this and
# the ctest registrations' STATS change with it.
file(WRITE ${WORK}/improve.json
     "{\"format\":\"felis-improve-1\",\"seed\":900,\"drops\":400,\"iterations\":3,"
     "\"min_samples\":6,\"margin_deg\":2.0,\"mirror\":true,\"sensor_noise\":true,"
     "\"source\":\"config/policies/extended-sarsa.qtab\",\"iteration\":${done},"
     "\"base_crc32\":${crc},\"stats\":[${STATS}],\"history\":[${history}],\"current\":[]}\n")

run_interrupted(3 err improve --resume ${WORK} --threads 2)
math(EXPR min_lines "${want} + 3")
expect_csv_head(${WORK}/improve.csv ${POLICIES}/extended-improve.csv ${min_lines} row rows)
math(EXPR fresh "${rows} - ${want}")
message(STATUS "the first ${fresh} drops of iteration ${ITERATION} equal the committed improve run's")
