# simulate-scenario: scenarios I, I-2, II, III of Nam et al. Section 5 (data/scenarios/*.toml) or a
# user's scenario file; end-to-end tests in tests/apps/simulate_scenario_test.cpp.
if(TARGET ftmr::scenario)
  add_executable(simulate-scenario ${CMAKE_CURRENT_SOURCE_DIR}/simulate-scenario.cpp)
  target_link_libraries(simulate-scenario PRIVATE ftmr::io ftmr::scenario ftmr_warnings)
  target_compile_definitions(simulate-scenario PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")
endif()
