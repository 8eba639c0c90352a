# SPDX-License-Identifier: MIT
# HIL over vcan (ctest label hil): the test binaries run on a vcan0 of this machine's kernel if
# it has CAN, otherwise inside a QEMU VM booting Debian's kernel (run_vcan.sh). It fails when
# the VM cannot start; it reports "skipped" (exit 77) only when a test binary says a check of
# its own did not run (a "NOTE ... not tested" line, e.g. the iface down/up check without root).
if(NOT TARGET felis_hal_socketcan)
  # Not a missing package: the backend is part of this tree (hal/socketcan).
  if(FELIS_REQUIRE_ALL)
    message(FATAL_ERROR "tests/hil: the SocketCAN backend (target felis_hal_socketcan) is not in "
                        "this build: the HIL tests would be lost")
  endif()
  message(WARNING "no felis_hal_socketcan: the HIL tests left out (FELIS_REQUIRE_ALL=OFF)")
  return()
endif()
# What run_vcan.sh uses, found now rather than when the test runs (it checks them again).
find_program(FELIS_QEMU_X86 qemu-system-x86_64)
felis_require(FELIS_QEMU_X86 "qemu-system-x86_64" "qemu-system-x86" "the HIL tests (label hil)")
foreach(tool cpio file modprobe depmod)
  find_program(FELIS_HIL_${tool} ${tool} PATHS /usr/sbin /sbin)
endforeach()
felis_require(FELIS_HIL_cpio "cpio" "cpio" "the HIL tests (label hil)")
felis_require(FELIS_HIL_file "file" "file" "the HIL tests (label hil)")
felis_require(FELIS_HIL_modprobe "modprobe" "kmod" "the HIL tests (label hil)")
felis_require(FELIS_HIL_depmod "depmod" "kmod" "the HIL tests (label hil)")
if(EXISTS /bin/busybox)
  execute_process(COMMAND file -bL /bin/busybox OUTPUT_VARIABLE busybox_kind ERROR_QUIET)
  if(busybox_kind MATCHES "statically linked|static-pie linked")
    set(FELIS_HIL_BUSYBOX TRUE)
  endif()
endif()
felis_require(FELIS_HIL_BUSYBOX "a static /bin/busybox" "busybox-static"
              "the HIL tests (label hil)")
execute_process(COMMAND dpkg-query -W -f=\${Status} linux-image-amd64 OUTPUT_VARIABLE kernel_status
                ERROR_QUIET)
if(kernel_status MATCHES "install ok installed")
  set(FELIS_HIL_KERNEL_PKG TRUE)
endif()
felis_require(FELIS_HIL_KERNEL_PKG "Debian's kernel for the vcan VM" "linux-image-amd64"
              "the HIL tests (label hil)")
find_program(FELIS_HIL_LOG2ASC log2asc)
felis_require(FELIS_HIL_LOG2ASC "log2asc" "can-utils" "the HIL tests (label hil)")
felis_require_python_modules(FELIS_HIL_PY_CAN can canmatrix.formats)
felis_require(FELIS_HIL_PY_CAN "the python3 modules can and canmatrix"
              "python3-can python3-canmatrix" "the HIL tests (label hil)")
if(NOT (FELIS_QEMU_X86 AND FELIS_HIL_cpio AND FELIS_HIL_file AND FELIS_HIL_modprobe AND
        FELIS_HIL_depmod AND FELIS_HIL_BUSYBOX AND FELIS_HIL_KERNEL_PKG AND FELIS_HIL_LOG2ASC AND
        FELIS_HIL_PY_CAN))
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
set_tests_properties(hil_vcan PROPERTIES LABELS hil TIMEOUT 900 SKIP_RETURN_CODE 77
                     ENVIRONMENT "FELIS_DBC=${PROJECT_SOURCE_DIR}/dbc/felis.dbc;QEMU_TIMEOUT_S=840")

# The harness must fail loudly when the VM cannot start (here: an empty "kernel"), never skip.
add_test(NAME hil_vcan_vm_failure_is_loud
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vcan.sh --work ${CMAKE_CURRENT_BINARY_DIR}/vcan-broken
                 --qemu-exit $<TARGET_FILE:qemu_exit> -- $<TARGET_FILE:hil_socketcan_test>)
set_tests_properties(hil_vcan_vm_failure_is_loud PROPERTIES LABELS hil TIMEOUT 120
                     ENVIRONMENT "FELIS_HIL_FORCE_VM=1;FELIS_HIL_KERNEL=/dev/null;QEMU_TIMEOUT_S=60"
                     PASS_REGULAR_EXPRESSION "HIL FAIL: the VM did not start")
