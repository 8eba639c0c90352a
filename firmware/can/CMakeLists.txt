# SPDX-License-Identifier: MIT
# felis::can: the portable CAN codec (MIT Mini Cheetah servo protocol, IMU, telemetry, lockstep
# frames). Integer-only, no heap, no OS headers: builds for the host and for arm-none-eabi.
add_library(felis_can_codec STATIC
  src/decoder.cpp
  src/messages.cpp
  src/mit.cpp
  src/scaling.cpp)
target_include_directories(felis_can_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(felis_can_codec PRIVATE felis_warnings)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(felis_can_codec PRIVATE -fno-exceptions -fno-rtti)
endif()
