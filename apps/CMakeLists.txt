# Thin CLIs: parse -> options struct -> library call -> report.
file(GLOB _app_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${_app_lists})
  include(${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
