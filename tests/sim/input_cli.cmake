# SPDX-License-Identifier: MIT
# Bad input to every command is a clear error, never a quiet wrong answer: values CLI11 would
# take as numbers (nan, inf, -1 for a seed), empty paths, files that cannot be read, robot
# files that say one thing and mean another, and falls that never land.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# felis ARGN "" must fail with expected_text: an empty last argument (an empty list element
# would vanish in expect_fail's ${ARGN}).
function(expect_fail_empty expected_text)
  execute_process(COMMAND ${FELIS} ${ARGN} "" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  string(FIND "${out}${err}" "${expected_text}" pos)
  if(rc EQUAL 0 OR pos EQUAL -1)
    message(FATAL_ERROR "felis ${ARGN} '': exit ${rc}, expected failure with '${expected_text}':\n${out}${err}")
  endif()
endfunction()

# ---- Every option of every command, found in its --help, gets the checks of its type ----
execute_process(COMMAND ${FELIS} --help OUTPUT_VARIABLE top_help)
string(REGEX MATCH "Subcommands:\n.*" subs_text "${top_help}")
string(REGEX MATCHALL "\n  [a-z]+ " subs "${subs_text}")
list(TRANSFORM subs STRIP)
list(LENGTH subs n_subs)
if(n_subs LESS 8)
  message(FATAL_ERROR "found ${n_subs} subcommands in felis --help: ${subs}")
endif()
set(n_float 0)
foreach(sub "" ${subs})
  execute_process(COMMAND ${FELIS} ${sub} --help OUTPUT_VARIABLE help)
  string(REGEX MATCHALL "\n  (-[a-zA-Z],)?--[a-z0-9-]+ (FLOAT|INT|UINT|TEXT)" options "${help}")
  foreach(line IN LISTS options)
    string(REGEX REPLACE "^\n  (-[a-zA-Z],)?(--[a-z0-9-]+) ([A-Z]+)$" "\\2;\\3" opt_type "${line}")
    list(GET opt_type 0 opt)
    list(GET opt_type 1 type)
    if(type STREQUAL "FLOAT")
      math(EXPR n_float "${n_float} + 1")
      # CLI11 reads these as doubles, and NaN passes every CLI::Range ("-nan" and "-inf" it
      # takes for options, refused already).
      foreach(bad nan NaN inf infinity 1e999)
        expect_fail("${opt}: '${bad}' is not a finite number" ${sub} ${opt} ${bad})
      endforeach()
      expect_fail("${opt}: '1x' is not a number" ${sub} ${opt} 1x)
      expect_fail_empty("${opt}: an empty value is not a number" ${sub} ${opt})
    elseif(type STREQUAL "UINT")
      # CLI11 would wrap -1 to 2^64 - 1, keep 2^64 + 1 as 2^64 - 1 and read 0x10 as 16.
      expect_fail("${opt}: '-1' is negative" ${sub} ${opt} -1)
      expect_fail("${opt}: '18446744073709551617' is too large" ${sub} ${opt} 18446744073709551617)
      expect_fail("${opt}: '0x10' is not a whole decimal number" ${sub} ${opt} 0x10)
    elseif(type STREQUAL "INT")
      expect_fail("${opt}: '1x' is not a whole decimal number" ${sub} ${opt} 1x)
      expect_fail("${opt}: '1.5' is not a whole decimal number" ${sub} ${opt} 1.5)
    elseif(type STREQUAL "TEXT")
      expect_fail_empty("${opt}: must not be empty" ${sub} ${opt})
    endif()
  endforeach()
endforeach()
# drop 5, train 7, improve 2, eval 1, plan 2, demo 2, plant 6: the scan must see them.
if(n_float LESS 25)
  message(FATAL_ERROR "only ${n_float} floating-point options found in the --help texts")
endif()
# 010 is ten (CLI11 alone reads octal 8).
execute_process(COMMAND ${FELIS} drop --seed 010 --json OUTPUT_VARIABLE out RESULT_VARIABLE rc)
string(JSON seed GET "${out}" seed)
if(NOT rc EQUAL 0 OR NOT seed EQUAL 10)
  message(FATAL_ERROR "felis drop --seed 010: exit ${rc}, seed ${seed}, expected 10")
endif()
foreach(sub train improve eval plan demo)
  expect_fail("--threads: Value 0 not in range 1" ${sub} --threads 0)
endforeach()
expect_fail("ends with a comma" drop --actions 3,)

# ---- Command-line overrides of the robot file: checked as the file's value, named ----
foreach(case "--height;-1;drop.height_m" "--gravity;-1;drop.gravity_m_s2"
        "--dt;-1;drop.physics_dt_s" "--height;0;drop.height_m")
  list(GET case 0 opt)
  list(GET case 1 value)
  list(GET case 2 key)
  expect_fail("(with ${opt} ${value}): ${key}: value ${value}" drop ${opt} ${value})
endforeach()
expect_fail("(with --dt 0.00015): drop.servo_dt_s: must be a whole multiple" drop --dt 0.00015)
execute_process(COMMAND ${FELIS} drop --height 0.5 --json OUTPUT_VARIABLE out RESULT_VARIABLE rc)
string(JSON t05 GET "${out}" fall_time_s)
execute_process(COMMAND ${FELIS} drop --json OUTPUT_VARIABLE out)
string(JSON t10 GET "${out}" fall_time_s)
if(NOT rc EQUAL 0 OR NOT t05 LESS t10)
  message(FATAL_ERROR "--height 0.5 falls ${t05} s, the default 1 m ${t10} s")
endif()

# ---- Robot files: a key twice, a number beyond double, a directory, a missing file ----
file(READ ${ROBOT} robot)
string(REPLACE "\"rear_mass_kg\": 0.099" "\"rear_mass_kg\": 0.099, \"rear_mass_kg\": 5.0" twice
       "${robot}")
if(twice STREQUAL robot)
  message(FATAL_ERROR "config/robot.json has no \"rear_mass_kg\": 0.099 to repeat")
endif()
file(WRITE ${WORK}/twice.json "${twice}")
expect_fail("twice.json: body.rear_mass_kg: given twice" --robot ${WORK}/twice.json params --check)
expect_fail("twice.json: body.rear_mass_kg: given twice" --robot ${WORK}/twice.json drop)
string(REPLACE "\"rear_mass_kg\": 0.099" "\"rear_mass_kg\": 1e999" huge "${robot}")
file(WRITE ${WORK}/huge.json "${huge}")
expect_fail("huge.json: body.rear_mass_kg: number overflow parsing '1e999'"
            --robot ${WORK}/huge.json params --check)
expect_fail("${WORK}: cannot read robot parameter file: it is a directory" --robot ${WORK} drop)
expect_fail("${WORK}/none.json: cannot read robot parameter file: No such file"
            params --check --robot ${WORK}/none.json)
run(${FELIS} params --check --robot ${ROBOT})

# ---- Policy and initial-condition files that cannot be read: the path and the reason ----
expect_fail("${WORK}: cannot read policy file: it is a directory" drop --policy ${WORK})
expect_fail("${WORK}: cannot read policy file: it is a directory"
            eval --policy paper --bound --bound-seed ${WORK} --initial random:1)
expect_fail("${WORK}/none.qtab: cannot read policy file: No such file" eval --policy ${WORK}/none.qtab)
expect_fail("${WORK}: cannot read initial conditions: it is a directory" eval --initial ${WORK})
expect_fail("random:0: N must be" eval --initial random:0)
expect_fail("sphere:1x: N must be" eval --initial sphere:1x)
foreach(line "nan,0" "1x,0" "200,0" "0,100" "1,2,3" "0;0" "1e999,0")
  file(WRITE ${WORK}/initial.txt "# psi_deg,theta_deg\n10,0\n${line}\n")
  expect_fail("initial.txt:3: expected psi_deg,theta_deg" eval --initial ${WORK}/initial.txt)
endforeach()
file(WRITE ${WORK}/initial.txt "# nothing\n")
expect_fail("initial.txt: no initial conditions" eval --initial ${WORK}/initial.txt)

# ---- A fall that never lands is never a perfect landing ----
# 100 m at g/4 is about 9 s of fall, beyond drop.max_fall_s (5 s).
string(REPLACE "\"height_m\": 1.0" "\"height_m\": 100.0" high "${robot}")
if(high STREQUAL robot)
  message(FATAL_ERROR "config/robot.json has no \"height_m\": 1.0 to change")
endif()
file(WRITE ${WORK}/high.json "${high}")
execute_process(COMMAND ${FELIS} --robot ${WORK}/high.json drop --json RESULT_VARIABLE rc
                OUTPUT_VARIABLE out)
string(JSON landed GET "${out}" landed)
string(JSON tilt TYPE "${out}" tilt_deg)
if(NOT rc EQUAL 2 OR landed OR NOT tilt STREQUAL "NULL")
  message(FATAL_ERROR "drop that never lands: exit ${rc} (want 2), ${out}")
endif()
expect_fail("no ground contact within 5.0 s" --robot ${WORK}/high.json drop)
expect_fail("touched the ground within drop.max_fall_s" --robot ${WORK}/high.json plan --beam 1
            --refine 0)
expect_fail("never touched the ground" --robot ${WORK}/high.json demo --out ${WORK}/demo)
execute_process(COMMAND ${FELIS} --robot ${WORK}/high.json eval --policy extended
                        --initial random:2 --bound --beam 1 --refine 0 --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "eval of falls that never land: exit ${rc}\n${err}")
endif()
string(JSON median GET "${out}" summary median_tilt_deg)
string(JSON bound GET "${out}" summary median_bound_tilt_deg)
string(JSON not_landed GET "${out}" summary not_landed)
string(JSON rate GET "${out}" summary on_feet_rate)
string(JSON case_tilt TYPE "${out}" cases 0 tilt_deg)
if(NOT median EQUAL 180 OR NOT bound EQUAL 180 OR NOT not_landed EQUAL 2 OR NOT rate EQUAL 0
   OR NOT case_tilt STREQUAL "NULL")
  message(FATAL_ERROR "falls that never land must count as the worst (180 deg), not as 0: ${out}")
endif()

# ---- Output that cannot be written: the path and the reason ----
expect_fail("/proc/felis: cannot create directory: No such file" train --episodes 1
            --out /proc/felis/run)
expect_fail("cannot write trace" drop --trace ${WORK}/none/trace.csv)
