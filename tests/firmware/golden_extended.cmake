# SPDX-License-Identifier: MIT
# The extended-policy golden falls (tests/data/golden_extended_*.bin): closed-loop falls of the
# deployable extended policy from several starts, recorded by `felis drop --trace` and turned
# into golden vectors with that table. The target replays them bit for bit and the benchmark
# counts their instructions per tick.
#   cmake -DFELIS=... -DGEN=... -DTABLE=... -DDATA=tests/data -DWORK=dir [-DWRITE=1] -P this
# WRITE=1 rewrites the committed files; otherwise they must equal what this run makes.
set(starts "180 0 1" "90 0 2" "-45 0 3" "135 10 4")  # psi0 theta0 seed
file(MAKE_DIRECTORY ${WORK})
foreach(start ${starts})
  separate_arguments(s UNIX_COMMAND "${start}")
  list(GET s 0 psi0)
  list(GET s 1 theta0)
  list(GET s 2 seed)
  string(REPLACE "-" "m" name "extended_${psi0}_${theta0}")
  set(trace ${WORK}/${name}.csv)
  set(out ${WORK}/golden_${name}.bin)
  execute_process(COMMAND ${FELIS} drop --policy ${TABLE} --psi0 ${psi0} --theta0 ${theta0}
                          --seed ${seed} --trace ${trace} --json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE landing)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "felis drop ${name} failed (${rc})")
  endif()
  string(JSON on_feet GET "${landing}" on_feet)
  if(NOT on_feet)
    message(FATAL_ERROR "${name}: the extended policy no longer lands on its feet: ${landing}")
  endif()
  execute_process(COMMAND ${GEN} ${trace} ${out} ${TABLE} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "felis_golden_gen ${name} failed (${rc})")
  endif()
  set(committed ${DATA}/golden_${name}.bin)
  if(WRITE)
    file(COPY_FILE ${out} ${committed})
  else()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${out} ${committed}
                    RESULT_VARIABLE differ)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "${committed} differs from what the plant and the controller give "
              "today; regenerate with `cmake --build <dir> --target felis_golden_files` "
              "after an intended change")
    endif()
  endif()
endforeach()
