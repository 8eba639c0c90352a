# SPDX-License-Identifier: MIT
# The `felis` command: one executable, one file per subcommand.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Open MPI: the same binary spreads train, improve, eval and plan over the ranks of mpirun/srun.
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "MPI (C++) not found: install the Debian packages openmpi-bin and "
                      "libopenmpi-dev (tools/setup-debian.sh installs them)")
endif()

add_executable(felis
  felis/main.cpp
  felis/cli_checks.cpp
  felis/cmd_drop.cpp
  felis/cmd_params.cpp
  felis/cmd_train.cpp
  felis/cmd_eval.cpp
  felis/eval_bound.cpp
  felis/cmd_export.cpp
  felis/cmd_improve.cpp
  felis/improve_checkpoint.cpp
  felis/initial_conditions.cpp
  felis/cmd_plan.cpp
  felis/cmd_plant.cpp
  felis/cmd_pil.cpp
  felis/drop_options.cpp
  felis/plant_bus.cpp
  felis/plant_lockstep.cpp
  felis/plant_options.cpp
  felis/plant_realtime.cpp
  felis/plant_slcan.cpp
  felis/checkpoint.cpp
  felis/run_control.cpp
  felis/ranks.cpp
  felis/mpi_pool.cpp
  felis/progress.cpp
  felis/cmd_demo.cpp
  felis/demo_data.cpp
  felis/demo_serve.cpp)
target_link_libraries(felis PRIVATE felis_sim felis_hal_socketcan CLI11::CLI11 nlohmann_json::nlohmann_json
                      MPI::MPI_CXX felis_warnings)
target_compile_definitions(felis PRIVATE OMPI_SKIP_MPICXX=1)  # the C API only
# felis demo inlines the page template and the npm packages from here (npm ci in tools/report).
target_compile_definitions(felis PRIVATE FELIS_REPORT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/report")
