# SPDX-License-Identifier: MIT
# HIL over vcan (ctest label hil): the test binaries run on a vcan0 of this machine's kernel if
# it has CAN, otherwise inside a QEMU VM booting Debian's kernel (run_vcan.sh). Never skipped.
if(NOT TARGET felis_hal_socketcan)
  return()
endif()
foreach(t hil_socketcan_test hil_lockstep_test)
  add_executable(${t} ${t}.cpp peer.cpp)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE felis_hal_socketcan felis_warnings)
endforeach()
add_dependencies(hil_lockstep_test felis-fw)  # found next to the test binary (or /aux in the VM)
# The lockstep HIL fall: felis plant + felis-fw over vcan0 against the in-process felis drop.
add_executable(hil_fall_test hil_fall_test.cpp peer.cpp)
target_include_directories(hil_fall_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_fall_test PRIVATE felis_hal_socketcan felis_warnings)
add_dependencies(hil_fall_test felis felis-fw)
# Real time and fault injection: felis plant + felis-fw free-running over vcan0.
add_executable(hil_realtime_test hil_realtime_test.cpp peer.cpp)
target_include_directories(hil_realtime_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hil_realtime_test PRIVATE felis_hal_socketcan felis_warnings)
add_dependencies(hil_realtime_test felis felis-fw)
# run_vcan.sh copies each --aux file to /aux under its own name: the data files get theirs here.
set(hil_aux_dir ${CMAKE_CURRENT_BINARY_DIR}/aux)
file(MAKE_DIRECTORY ${hil_aux_dir})
configure_file(${PROJECT_SOURCE_DIR}/config/robot.json ${hil_aux_dir}/robot.json COPYONLY)
foreach(policy paper extended)
  configure_file(${PROJECT_SOURCE_DIR}/config/policies/${policy}.qtab ${hil_aux_dir}/${policy}.qtab
                 COPYONLY)
endforeach()

add_executable(qemu_exit qemu_exit.c)
target_link_libraries(qemu_exit PRIVATE felis_warnings)

set(hil_dir ${CMAKE_CURRENT_BINARY_DIR}/vcan)
add_test(NAME hil_vcan
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vcan.sh --work ${hil_dir}
                 --qemu-exit $<TARGET_FILE:qemu_exit> --aux $<TARGET_FILE:felis-fw>
                 --aux $<TARGET_FILE:felis> --aux ${hil_aux_dir}/robot.json
                 --aux ${hil_aux_dir}/paper.qtab --aux ${hil_aux_dir}/extended.qtab
                 -- $<TARGET_FILE:hil_socketcan_test> $<TARGET_FILE:hil_lockstep_test>
                    $<TARGET_FILE:hil_fall_test> $<TARGET_FILE:hil_realtime_test>)
# The real-time runs slow down with the host's load (hil_realtime_test.cpp): room for that.
set_tests_properties(hil_vcan PROPERTIES LABELS hil TIMEOUT 300
                     ENVIRONMENT "FELIS_DBC=${PROJECT_SOURCE_DIR}/dbc/felis.dbc;QEMU_TIMEOUT_S=240")

# The harness must fail loudly when the VM cannot start (here: an empty "kernel"), never skip.
add_test(NAME hil_vcan_vm_failure_is_loud
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vcan.sh --work ${CMAKE_CURRENT_BINARY_DIR}/vcan-broken
                 --qemu-exit $<TARGET_FILE:qemu_exit> -- $<TARGET_FILE:hil_socketcan_test>)
set_tests_properties(hil_vcan_vm_failure_is_loud PROPERTIES LABELS hil TIMEOUT 120
                     ENVIRONMENT "FELIS_HIL_FORCE_VM=1;FELIS_HIL_KERNEL=/dev/null;QEMU_TIMEOUT_S=60"
                     PASS_REGULAR_EXPRESSION "HIL FAIL: the VM did not start")
