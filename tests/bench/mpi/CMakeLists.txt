# SPDX-License-Identifier: MIT
# The MPI throughput and balance script, run once small as a smoke test (figures: docs/).
find_program(FELIS_BENCH_MPIRUN NAMES mpirun)
felis_require(FELIS_BENCH_MPIRUN "mpirun (Open MPI)" "openmpi-bin" "the MPI benchmark smoke test")
if(FELIS_BENCH_MPIRUN)
  add_test(NAME bench_mpi_smoke
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_bench.py $<TARGET_FILE:felis>
                   --cases 4 --bound-cases 4 --repeats 1 --refine 0
                   --improve-drops 1)
  set_tests_properties(bench_mpi_smoke PROPERTIES LABELS "bench;mpi" TIMEOUT 600)
endif()
