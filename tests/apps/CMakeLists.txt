# End-to-end tests of the CLIs in apps/ (one Catch2 executable; each test runs a built CLI).
if(TARGET design-tilt-angle)
  ftmr_add_test(NAME test_apps
    SOURCES
      design_tilt_angle_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  add_dependencies(test_apps design-tilt-angle)
  target_compile_definitions(test_apps PRIVATE FTMR_DESIGN_TILT_ANGLE_EXE="$<TARGET_FILE:design-tilt-angle>")
endif()
