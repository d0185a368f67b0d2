# design-tilt-angle: uniform tilt design for single-rotor-failure tolerance (ftmr_analysis).
if(TARGET ftmr_analysis)
  add_executable(design-tilt-angle ${CMAKE_CURRENT_SOURCE_DIR}/design-tilt-angle.cpp)
  target_link_libraries(design-tilt-angle PRIVATE ftmr::io ftmr_warnings)
endif()
