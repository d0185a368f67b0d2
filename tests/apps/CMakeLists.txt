# End-to-end tests of the CLIs in apps/ (one Catch2 executable; each test runs a built CLI).
if(TARGET design-tilt-angle AND TARGET optimise-phiPE AND TARGET ftmr-report AND TARGET simulate-scenario AND TARGET hover-after-failure AND TARGET import-airframe AND TARGET ftmr-html-report AND TARGET verify-envelope AND TARGET ftmr-merge)
  ftmr_add_test(NAME test_apps
    SOURCES
      design_tilt_angle_test.cpp
      cli_contract_test.cpp
      simulate_scenario_test.cpp
      import_airframe_test.cpp
      html_report_test.cpp
      vehicle_defaults_cli_test.cpp
      verify_envelope_test.cpp
      sharded_sweeps_test.cpp
      hostile_inputs_test.cpp
    RUN_PROCESS
    LIBS nlohmann_json::nlohmann_json tinyxml2::tinyxml2 ftmr::core)
  add_dependencies(test_apps design-tilt-angle optimise-phiPE ftmr-report simulate-scenario hover-after-failure import-airframe ftmr-html-report verify-envelope ftmr-merge)
  target_compile_definitions(test_apps PRIVATE
    FTMR_DESIGN_TILT_ANGLE_EXE="$<TARGET_FILE:design-tilt-angle>"
    FTMR_OPTIMISE_PHIPE_EXE="$<TARGET_FILE:optimise-phiPE>"
    FTMR_REPORT_EXE="$<TARGET_FILE:ftmr-report>"
    FTMR_SIMULATE_SCENARIO_EXE="$<TARGET_FILE:simulate-scenario>"
    FTMR_HOVER_AFTER_FAILURE_EXE="$<TARGET_FILE:hover-after-failure>"
    FTMR_IMPORT_AIRFRAME_EXE="$<TARGET_FILE:import-airframe>"
    FTMR_HTML_REPORT_EXE="$<TARGET_FILE:ftmr-html-report>"
    FTMR_VERIFY_ENVELOPE_EXE="$<TARGET_FILE:verify-envelope>"
    FTMR_MERGE_EXE="$<TARGET_FILE:ftmr-merge>"
    FTMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
