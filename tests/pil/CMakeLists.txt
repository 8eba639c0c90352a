# SPDX-License-Identifier: MIT
# Processor in the loop (ctest label pil): the Cortex-M4 and Cortex-M3 flight images under
# qemu-system-arm fly the Bullet plant over slcan (felis pil) and must land exactly as the
# in-process loop (felis drop) does with the table they embed; a silenced servo must trip the
# image's watchdog. The images come from the cross build trees (the presets' build/cortex-m4 and
# build/cortex-m3 unless FELIS_PIL_M4_BUILD / FELIS_PIL_M3_BUILD say otherwise); the fixture
# test pil.images builds them first (configuring a tree from its preset if needed), so
# `ctest -L pil` needs no other step, and a missing image fails the tests: they never skip.
# The project's own targets: a build without them is a broken tree, never a reason to skip.
if(NOT TARGET felis)
  message(FATAL_ERROR "tests/pil: the felis command (target felis, tools/) is not in this build: "
                      "the PIL tests would be lost")
endif()
set(FELIS_PIL_M4_BUILD ${PROJECT_SOURCE_DIR}/build/cortex-m4 CACHE PATH
    "Cortex-M4 build tree whose felis-fw.elf the pil tests fly")
set(FELIS_PIL_M3_BUILD ${PROJECT_SOURCE_DIR}/build/cortex-m3 CACHE PATH
    "Cortex-M3 build tree whose felis-fw.elf the pil tests fly")
set(pil_test ${CMAKE_CURRENT_SOURCE_DIR}/pil_test.py)
set(pil_out ${CMAKE_CURRENT_BINARY_DIR}/out)

add_test(NAME pil.images
         COMMAND sh -c "\"$1\" \"$2\" \"$3\" cortex-m4 && \"$1\" \"$2\" \"$4\" cortex-m3"
                 build_images ${CMAKE_CURRENT_SOURCE_DIR}/build_images.sh ${PROJECT_SOURCE_DIR}
                 ${FELIS_PIL_M4_BUILD} ${FELIS_PIL_M3_BUILD})
set_tests_properties(pil.images PROPERTIES LABELS pil TIMEOUT 900 FIXTURES_SETUP pil_images)

# One fall per test (8-20 s each under QEMU, depending on the host's load), so ctest -j spreads
# them. The starts: upside down, on its side, 45 deg the other way, and five of felis eval's
# `random` kind with IMU noise and 10 % robot randomization.
foreach(core m4 m3)
  string(TOUPPER ${core} CORE)
  set(build ${FELIS_PIL_${CORE}_BUILD})
  # name|arguments, the arguments separated by '|' too (list items cannot hold ';').
  set(cases "psi180|--psi0|180" "psi90|--psi0|90" "psi-45|--psi0|-45")
  foreach(i 0 1 2 3 4)
    list(APPEND cases "random${i}|--random|${i}|--randomize|10")
  endforeach()
  foreach(c ${cases})
    string(REPLACE "|" ";" c "${c}")
    list(POP_FRONT c name)
    set(args ${c})
    add_test(NAME pil.${core}.${name}
             COMMAND /usr/bin/python3 ${pil_test} compare --felis $<TARGET_FILE:felis>
                     --build ${build} --out ${pil_out}/${core} --name ${name} ${args})
  endforeach()
  add_test(NAME pil.${core}.watchdog_servo2
           COMMAND /usr/bin/python3 ${pil_test} watchdog --felis $<TARGET_FILE:felis>
                   --build ${build} --out ${pil_out}/${core} --name watchdog_servo2)
endforeach()
add_test(NAME pil.m4.lossy_bus_differs
         COMMAND /usr/bin/python3 ${pil_test} lossy --felis $<TARGET_FILE:felis>
                 --build ${FELIS_PIL_M4_BUILD} --out ${pil_out}/m4 --name lossy)
# Through a real SocketCAN interface: in the HIL VM (tests/hil/run_vcan.sh --mcu), slcand attaches
# the M4 image's slcan UART as slcan0 and felis plant --can slcan0 --lockstep flies against it.
# It needs the HIL VM's pieces (tests/hil, which defines qemu_exit): with FELIS_REQUIRE_ALL they
# are required there, so a missing qemu_exit is a broken tree; without, tests/hil warned that it
# left the HIL group out, and this test goes with it, said here too.
if(TARGET qemu_exit)
  add_test(NAME pil.m4.hil_slcan0
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_hil_slcan.sh ${FELIS_PIL_M4_BUILD}
                   $<TARGET_FILE:felis> $<TARGET_FILE:qemu_exit> ${CMAKE_CURRENT_BINARY_DIR}/vm)
elseif(FELIS_REQUIRE_ALL)
  message(FATAL_ERROR "tests/pil: no qemu_exit target (tests/hil): pil.m4.hil_slcan0 would be "
                      "lost")
else()
  message(WARNING "tests/pil: the HIL group is left out (FELIS_REQUIRE_ALL=OFF), and with it "
                  "pil.m4.hil_slcan0")
endif()

# Bad input and images that do not fly: clear errors (pil_cli.cmake).
add_test(NAME pil.cli COMMAND ${CMAKE_COMMAND} -DFELIS=$<TARGET_FILE:felis>
         -DIMAGE_DIR=${FELIS_PIL_M4_BUILD}/bin -P ${CMAKE_CURRENT_SOURCE_DIR}/pil_cli.cmake)
get_property(pil_tests DIRECTORY PROPERTY TESTS)
list(REMOVE_ITEM pil_tests pil.images)
set_tests_properties(${pil_tests} PROPERTIES LABELS pil TIMEOUT 300 FIXTURES_REQUIRED pil_images)
set_tests_properties(pil.cli PROPERTIES LABELS "pil;cli")
if(TEST pil.m4.hil_slcan0)
  set_tests_properties(pil.m4.hil_slcan0 PROPERTIES LABELS "pil;hil" TIMEOUT 400
                       ENVIRONMENT "FELIS_DBC=${PROJECT_SOURCE_DIR}/dbc/felis.dbc;QEMU_TIMEOUT_S=300")
endif()
