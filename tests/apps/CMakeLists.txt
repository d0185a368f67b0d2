# End-to-end tests of the CLIs in apps/ (one Catch2 executable; each test runs a built CLI).
if(TARGET design-tilt-angle AND TARGET simulate-scenario)
  ftmr_add_test(NAME test_apps
    SOURCES
      design_tilt_angle_test.cpp
      simulate_scenario_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  add_dependencies(test_apps design-tilt-angle simulate-scenario)
  target_compile_definitions(test_apps PRIVATE
    FTMR_DESIGN_TILT_ANGLE_EXE="$<TARGET_FILE:design-tilt-angle>"
    FTMR_SIMULATE_SCENARIO_EXE="$<TARGET_FILE:simulate-scenario>")
endif()
