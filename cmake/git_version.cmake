# Run at build time (not configure time), so that a binary built after a new
# commit names that commit. Writes OUT only when its text changes, so an
# unchanged commit rebuilds nothing. "-dirty" marks a build from a tree whose
# tracked files differ from the commit: runs from it do not count in docs/.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
  set(date "unknown")
else()
  execute_process(COMMAND git log -1 --format=%cd --date=iso WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE date OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    string(APPEND commit "-dirty")
  endif()
endif()
set(text "#pragma once\n#define MPSPH_GIT_COMMIT \"${commit}\"\n#define MPSPH_GIT_DATE \"${date}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
