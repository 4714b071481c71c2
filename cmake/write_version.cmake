# Writes granmd/version.hpp with the git revision of the sources being built (run at every
# build by the granmd_version target; configure_file rewrites the header only when the text
# changes, so an unchanged revision recompiles nothing). "-dirty": the sources differ from it.
#   cmake -DSRC=<source dir> -DOUT=<header> -DPROJECT_VERSION=<x.y.z> -P write_version.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE GRANMD_GIT_REV RESULT_VARIABLE rev_rc
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rev_rc EQUAL 0 OR NOT GRANMD_GIT_REV)
  set(GRANMD_GIT_REV "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD -- src apps bench CMakeLists.txt
    WORKING_DIRECTORY ${SRC} RESULT_VARIABLE dirty_rc ERROR_QUIET)
  if(NOT dirty_rc EQUAL 0)
    string(APPEND GRANMD_GIT_REV "-dirty")
  endif()
endif()
configure_file(${SRC}/src/granmd/version.hpp.in ${OUT} @ONLY)
