# ctest script: compiles (-fsyntax-only) PROBE, a file that includes HEADER, with exactly the
# include directories INCLUDES ('|'-separated) and checks the outcome:
#   EXPECT=PASS  it compiles;
#   EXPECT=FAIL  it fails because HEADER is not found (HEADER itself exists under SOURCE_INCLUDE,
#                so the failure is the module boundary, not a typo).
# Usage: cmake -DCOMPILER=... -DINCLUDES=a|b -DPROBE=... -DHEADER=... -DEXPECT=PASS|FAIL
#              [-DSOURCE_INCLUDE=<repo>/include] -P check_include.cmake
foreach(v COMPILER PROBE HEADER EXPECT)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "check_include.cmake: ${v} not set")
  endif()
endforeach()
if(DEFINED SOURCE_INCLUDE AND NOT "${SOURCE_INCLUDE}" STREQUAL "" AND NOT EXISTS "${SOURCE_INCLUDE}/${HEADER}")
  message(FATAL_ERROR "check_include.cmake: ${SOURCE_INCLUDE}/${HEADER} does not exist")
endif()
string(REPLACE "|" ";" dirs "${INCLUDES}")
set(args)
foreach(d IN LISTS dirs)
  list(APPEND args "-I${d}")
endforeach()
execute_process(COMMAND ${COMPILER} -std=c++17 -fsyntax-only ${args} ${PROBE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REPLACE ";" " " shown "${args}")
if(EXPECT STREQUAL "PASS")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "expected ${HEADER} to compile with ${shown}, but:\n${out}${err}")
  endif()
  message(STATUS "ok: ${HEADER} compiles with ${shown}")
elseif(EXPECT STREQUAL "FAIL")
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected ${HEADER} to be unreachable with ${shown}, but it compiled")
  endif()
  string(REPLACE "." "\\." header_re "${HEADER}")
  if(NOT err MATCHES "${header_re}'?(: No such file or directory| file not found)")
    message(FATAL_ERROR "expected '${HEADER}: No such file or directory', got:\n${out}${err}")
  endif()
  message(STATUS "ok: ${HEADER} is not found with ${shown}")
else()
  message(FATAL_ERROR "check_include.cmake: EXPECT must be PASS or FAIL, got '${EXPECT}'")
endif()
