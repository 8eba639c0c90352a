# SPDX-License-Identifier: MIT
# hal/socketcan: the Linux SocketCAN frame port (CAN_RAW) under the portable CAN board, and the
# candump -L logger.
add_library(felis_hal_socketcan STATIC
  src/board.cpp
  src/can_socket.cpp
  src/candump_log.cpp)
target_include_directories(felis_hal_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(felis_hal_socketcan PUBLIC felis_hal_canbus felis_can_codec felis_hal felis_firmware
                      PRIVATE felis_warnings)

# felis-fw --can IFACE: the firmware core on this backend as a Linux program (no Bullet).
add_executable(felis-fw app/felis_fw_main.cpp)
find_package(CLI11 REQUIRED)
target_link_libraries(felis-fw PRIVATE felis_hal_socketcan felis_firmware CLI11::CLI11
                      felis_warnings)
target_compile_definitions(felis-fw PRIVATE FELIS_POLICY_DIR="${PROJECT_SOURCE_DIR}/config/policies")
