# SPDX-License-Identifier: MIT
# felis export: the deployable form of each committed table; a deployable input is copied
# unchanged; bad input or an unwritable output fails naming the file and leaves no file at
# --out; felis improve refuses a deployable table. With -DCOMMITTED=ON it also checks that
# the committed config/policies/*.fpol are what the command writes today.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(expect_same_bytes a b)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${a} ${b} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${a} differs from ${b}")
  endif()
endfunction()

if(COMMITTED)
  foreach(name paper extended)
    run(${FELIS} export --policy ${name} --out ${WORK}/${name}.fpol)
    expect_same_bytes(${WORK}/${name}.fpol ${POLICIES}/${name}.fpol)
  endforeach()
  return()
endif()

execute_process(COMMAND ${FELIS} export --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
foreach(text --policy --out "one action index per state" "refused by improve")
  string(FIND "${help}" "${text}" pos)
  if(NOT rc EQUAL 0 OR pos EQUAL -1)
    message(FATAL_ERROR "felis export --help lacks '${text}':\n${help}")
  endif()
endforeach()

# A path works like a name, and the deployable form of a deployable table is the same file.
run(${FELIS} export --policy ${POLICIES}/paper.qtab --out ${WORK}/paper.fpol)
file(SIZE ${WORK}/paper.fpol size)
if(NOT size EQUAL 1116)
  message(FATAL_ERROR "paper.fpol: ${size} bytes, expected 88 + 1024 + 4")
endif()
run(${FELIS} export --policy ${WORK}/paper.fpol --out ${WORK}/again.fpol)
expect_same_bytes(${WORK}/paper.fpol ${WORK}/again.fpol)
if(EXISTS ${WORK}/paper.fpol.tmp OR EXISTS ${WORK}/again.fpol.tmp)
  message(FATAL_ERROR "export left its temporary file")
endif()

# Bad input and output: an error naming the file, nothing written at --out.
expect_fail("missing.qtab: cannot read policy file" export --policy ${WORK}/missing.qtab
            --out ${WORK}/a.fpol)
file(WRITE ${WORK}/corrupt.qtab "FQTB this is not a table")
expect_fail("corrupt.qtab: refused policy table" export --policy ${WORK}/corrupt.qtab
            --out ${WORK}/b.fpol)
execute_process(COMMAND head -c 1000 ${POLICIES}/paper.qtab OUTPUT_FILE ${WORK}/truncated.qtab)
expect_fail("truncated.qtab: refused policy table" export --policy ${WORK}/truncated.qtab --out ${WORK}/c.fpol)
expect_fail("/nonexistent/dir/d.fpol: cannot write" export --policy paper
            --out /nonexistent/dir/d.fpol)
expect_fail("--out" export --policy paper)
expect_fail("--policy" export --out ${WORK}/e.fpol)
foreach(f a b c e)
  if(EXISTS ${WORK}/${f}.fpol OR EXISTS ${WORK}/${f}.fpol.tmp)
    message(FATAL_ERROR "a failed export left ${WORK}/${f}.fpol")
  endif()
endforeach()
# An existing file at --out survives a failed export untouched.
file(WRITE ${WORK}/keep.fpol "previous")
expect_fail("corrupt.qtab" export --policy ${WORK}/corrupt.qtab --out ${WORK}/keep.fpol)
file(READ ${WORK}/keep.fpol kept)
if(NOT kept STREQUAL "previous")
  message(FATAL_ERROR "a failed export changed an existing --out file")
endif()

# Improvement needs Q values: a deployable table is refused before any work, naming the file.
expect_fail("paper.fpol: a deployable table: it holds actions only" improve --policy
            ${WORK}/paper.fpol --drops 1 --out ${WORK}/improve)
