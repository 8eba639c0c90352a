# SPDX-License-Identifier: MIT
# The `felis` command: one executable, one file per subcommand.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(felis
  felis/main.cpp
  felis/cmd_drop.cpp
  felis/cmd_params.cpp
  felis/cmd_train.cpp
  felis/cmd_eval.cpp
  felis/checkpoint.cpp
  felis/progress.cpp)
target_link_libraries(felis PRIVATE felis_sim CLI11::CLI11 nlohmann_json::nlohmann_json
                      felis_warnings)
