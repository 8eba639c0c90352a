# SPDX-License-Identifier: MIT
# felis_add_image(<name> CONSOLE semihost|uart SOURCES <src>... [LIBS <lib>...])
#
# Adds a Cortex-M executable <name>.elf in bin/ linked with the board support
# (felis_cortexm), one console backend and LIBS, using the board's linker script. POST_BUILD
# it runs the gates that fail the BUILD (toolchain/check_image.sh: no allocation/exception
# symbols; no float helpers on an FPU-less board) and prints the size/stack report
# (toolchain/size_report.py, which also fails the build if the worst-case stack exceeds the
# reserved stack). Figures land in bin/<name>.size.json for the benchmark script.
# REPORT_ALWAYS: also print the report on every build, even when nothing relinked.
# BUDGET: the image ships; its flash and RAM must fit the small parts felis targets (64 KiB of
# flash, 8 KiB of RAM, e.g. an STM32F303K8), or the build fails.
include_guard(GLOBAL)

function(felis_add_image name)
  cmake_parse_arguments(ARG "REPORT_ALWAYS;BUDGET" "CONSOLE" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_CONSOLE)
    set(ARG_CONSOLE semihost)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  set(ld_script ${FELIS_TOOLCHAIN_DIR}/ld/${FELIS_BOARD}.ld)
  target_link_libraries(${name} PRIVATE felis_cortexm felis_cortexm_console_${ARG_CONSOLE}
                        ${ARG_LIBS} felis_warnings)
  target_link_options(${name} PRIVATE -T${ld_script} -L${FELIS_TOOLCHAIN_DIR}/ld
                      -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  set_target_properties(${name} PROPERTIES SUFFIX .elf
                        LINK_DEPENDS "${ld_script};${FELIS_TOOLCHAIN_DIR}/ld/sections.ld")

  # Objects whose -fcallgraph-info output feeds the stack analysis: the image's own and those
  # of every object/static library it links.
  set(objects $<TARGET_OBJECTS:${name}> $<TARGET_OBJECTS:felis_cortexm>
              $<TARGET_OBJECTS:felis_cortexm_console_${ARG_CONSOLE}>)
  foreach(lib ${ARG_LIBS})
    if(TARGET ${lib})
      get_target_property(type ${lib} TYPE)
      if(type STREQUAL "STATIC_LIBRARY" OR type STREQUAL "OBJECT_LIBRARY")
        list(APPEND objects $<TARGET_OBJECTS:${lib}>)
      endif()
    endif()
  endforeach()
  set(gate_args)
  if(NOT FELIS_BOARD_HAS_FPU)
    set(gate_args --no-float)
  endif()
  set(report_args)
  if(FELIS_BOARD_HAS_FPU)
    list(APPEND report_args --fpu)
  endif()
  if(ARG_BUDGET)
    list(APPEND report_args --budget)
  endif()
  set(report_cmd ${Python3_EXECUTABLE} ${FELIS_TOOLCHAIN_DIR}/size_report.py
                 --elf $<TARGET_FILE:${name}> ${report_args}
                 --json $<TARGET_FILE_DIR:${name}>/${name}.size.json --objects ${objects})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND sh ${FELIS_TOOLCHAIN_DIR}/check_image.sh ${gate_args} $<TARGET_FILE:${name}>
    COMMAND ${report_cmd}
    COMMAND_EXPAND_LISTS
    VERBATIM)
  if(ARG_REPORT_ALWAYS)
    add_custom_target(${name}-size ALL COMMAND ${report_cmd} DEPENDS ${name}
                      COMMENT "Size report of ${name}.elf" COMMAND_EXPAND_LISTS VERBATIM)
  endif()
endfunction()
