ftmr_add_test(NAME test_scenario
  SOURCES scenario_test.cpp scenario_file_test.cpp work_test.cpp fuzz_regression_test.cpp vehicle_values_test.cpp envelope_test.cpp early_end_test.cpp
  LIBS ftmr::scenario ftmr::core)
