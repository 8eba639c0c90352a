# SPDX-License-Identifier: MIT
# felis under Open MPI: the same bytes for any number of ranks (label mpi).
find_program(FELIS_MPIRUN NAMES mpirun)
felis_require(FELIS_MPIRUN "mpirun (Open MPI)" "openmpi-bin" "the MPI reproducibility test")
if(FELIS_MPIRUN)
  add_test(NAME felis_mpi_same_bytes
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_repro.py $<TARGET_FILE:felis>
                   ${FELIS_MPIRUN} ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(felis_mpi_same_bytes PROPERTIES LABELS "mpi" TIMEOUT 1500)
endif()
