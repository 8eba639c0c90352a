# SPDX-License-Identifier: MIT
# What the test suite needs beyond the build itself. By default (FELIS_REQUIRE_ALL=ON, the
# presets) a missing piece stops the configure, naming the Debian package that provides it:
# a test group that quietly does not exist would let the suite pass what it never ran.
# -DFELIS_REQUIRE_ALL=OFF builds what it can and warns about each group it leaves out.
option(FELIS_REQUIRE_ALL
       "fail at configure when a dependency of a test group is missing (OFF: warn, leave it out)"
       ON)

# felis_require(<var> <what> <debian packages> <what is left out without it>): <var> is a
# variable that is true when the dependency was found (a find_program/find_file result, or a
# flag set by the caller). Returns quietly when it is; otherwise fails, or warns when
# FELIS_REQUIRE_ALL is OFF, and the caller leaves the group out.
function(felis_require var what packages left_out)
  set(remedy "install the Debian package(s) ${packages} (tools/setup-debian.sh installs them)")
  felis_require_remedy(${var} "${what}" "${remedy}" "${left_out}")
endfunction()

# The same with the remedy in words, for what no Debian package provides.
function(felis_require_remedy var what remedy left_out)
  if(${var})
    return()
  endif()
  if(FELIS_REQUIRE_ALL)
    message(FATAL_ERROR "${what} not found: ${remedy}, or configure with -DFELIS_REQUIRE_ALL=OFF "
                        "to build without ${left_out}")
  endif()
  message(WARNING "${what} not found: leaving out ${left_out} (FELIS_REQUIRE_ALL=OFF); to have "
                  "them, ${remedy}")
endfunction()

# felis_require_python_modules(<var> <module>...): sets <var> to TRUE when /usr/bin/python3
# (what the tests run) imports every module.
function(felis_require_python_modules var)
  set(imports "")
  foreach(m ${ARGN})
    string(APPEND imports "import ${m}; ")
  endforeach()
  execute_process(COMMAND /usr/bin/python3 -c "${imports}" RESULT_VARIABLE rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(${var} TRUE PARENT_SCOPE)
  else()
    set(${var} FALSE PARENT_SCOPE)
  endif()
endfunction()
