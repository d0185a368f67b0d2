ftmr_add_test(NAME test_core
  SOURCES airframe_io_test.cpp effectiveness_test.cpp report_test.cpp fuzz_regression_test.cpp numerics_test.cpp
    validation_test.cpp
  LIBS ftmr::core)
