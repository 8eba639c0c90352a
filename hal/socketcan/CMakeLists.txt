# SPDX-License-Identifier: MIT
# hal/socketcan: the Linux SocketCAN backend (CAN_RAW) and the candump -L logger.
if(NOT TARGET felis_can_codec)
  add_subdirectory(${PROJECT_SOURCE_DIR}/firmware/can ${PROJECT_BINARY_DIR}/firmware/can)
endif()
add_library(felis_hal_socketcan STATIC
  src/board.cpp
  src/bus_model.cpp
  src/can_socket.cpp
  src/candump_log.cpp
  src/units.cpp)
target_include_directories(felis_hal_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(felis_hal_socketcan PUBLIC felis_can_codec felis_hal felis_firmware
                      PRIVATE felis_warnings)

# felis-fw --can IFACE: the firmware core on this backend as a Linux program (no Bullet).
add_executable(felis-fw app/felis_fw_main.cpp)
target_link_libraries(felis-fw PRIVATE felis_hal_socketcan felis_firmware felis_warnings)
