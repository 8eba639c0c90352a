# SPDX-License-Identifier: MIT
# --fault on the command line: a bad spec is an error naming the option, for every command that
# takes one; felis eval under faults is the same whatever --threads; a silenced servo keeps the
# robot from righting itself where the healthy one lands on its feet.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

expect_fail("--fault: 'servo3': unknown item" eval --fault servo3 --initial random:1)
expect_fail("--fault: 'loss=1.5': must be in [0, 0.99]" drop --policy extended --fault loss=1.5)
expect_fail("--fault: 'imu@x': 'x' is not a number" eval --fault imu@x --initial random:1)
expect_fail("--fault: 'servo1@0.2': servo1 given twice" eval --fault servo1@0.1,servo1@0.2
            --initial random:1)
expect_fail("--fault requires --policy" drop --fault loss=0.1)
# The plant refuses the spec before it opens any interface, and takes one spelling only.
expect_fail("--fault: 'bogus': unknown item" plant --can felis-none0 --lockstep --fault bogus)
expect_fail("excludes" plant --can felis-none0 --fault loss=0.1 --drop-fraction 0.1)

function(eval_json out_var)
  execute_process(COMMAND ${FELIS} eval --policy extended ${ARGN} --json RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "felis eval ${ARGN}: exit ${rc}\n${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# Same seed, same bits, on one thread or two.
eval_json(one --initial random:6 --fault loss=0.05 --threads 1)
eval_json(two --initial random:6 --fault loss=0.05 --threads 2)
if(NOT one STREQUAL two)
  message(FATAL_ERROR "eval --fault loss=0.05 differs with --threads:\n${one}\n${two}")
endif()
string(JSON fault GET "${one}" summary fault)
if(NOT fault STREQUAL "loss=0.05")
  message(FATAL_ERROR "eval --fault loss=0.05 reports the fault as '${fault}'")
endif()
# --fault none flies the direct loop: the output of a run without --fault.
eval_json(none --initial random:6 --fault none --threads 2)
eval_json(plain --initial random:6 --threads 2)
if(NOT none STREQUAL plain)
  message(FATAL_ERROR "eval --fault none differs from eval:\n${none}\n${plain}")
endif()

# Servo 1 silent from the start: the board and the controller hold the servos safe before
# the release, and the robot lands as the unlearned one, on its back.
foreach(fault none servo1@0)
  execute_process(COMMAND ${FELIS} drop --policy extended --fault ${fault} --json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  string(JSON on_feet_${fault} GET "${out}" on_feet)
  string(JSON tilt_${fault} GET "${out}" tilt_deg)
endforeach()
if(NOT on_feet_none OR on_feet_servo1@0 OR tilt_servo1@0 LESS 150)
  message(FATAL_ERROR "drop --fault: healthy on its feet ${on_feet_none}; servo 1 silenced: "
                      "on its feet ${on_feet_servo1@0}, tilt ${tilt_servo1@0} deg")
endif()
