# Thin CLIs: parse -> options struct -> library call -> report.
file(GLOB _app_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${_app_lists})
  include(${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()

# `cmake --build <tree> --target ftmr_apps`: every CLI above and the libraries they link, nothing
# else (no tests, no benchmarks). Command 1 (scripts/run.sh) builds only this target.
get_property(_app_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
add_custom_target(ftmr_apps)
add_dependencies(ftmr_apps ${_app_targets})
