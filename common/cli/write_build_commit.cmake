# Writes OUT, a header with the git commit of SOURCE_DIR (empty outside a git checkout, e.g. in a
# Docker build context without .git) and whether tracked files differ from it. Run at every build;
# the file is rewritten only when its content changes, so an unchanged commit recompiles nothing.
set(commit "")
set(modified 0)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE rc ERROR_QUIET)
  if(NOT rc EQUAL 0)
    set(commit "")
  else()
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} diff-index --quiet HEAD --
                    RESULT_VARIABLE dirty ERROR_QUIET)
    if(NOT dirty EQUAL 0)
      set(modified 1)
    endif()
  endif()
endif()
set(text "#pragma once\n#define DLC_GIT_COMMIT \"${commit}\"\n#define DLC_GIT_MODIFIED ${modified}\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
