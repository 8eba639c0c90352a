# SPDX-License-Identifier: MIT
# hal/sim: the in-process board the Bullet plant (sim_host) drives.
add_library(felis_hal_sim STATIC src/sim_board.cpp)
target_include_directories(felis_hal_sim PUBLIC include)
target_link_libraries(felis_hal_sim PUBLIC felis_hal felis_firmware PRIVATE felis_warnings)
