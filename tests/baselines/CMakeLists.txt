ftmr_add_test(NAME test_baselines
  SOURCES reference_governor_test.cpp predictive_governor_test.cpp
  LIBS ftmr::baselines)
