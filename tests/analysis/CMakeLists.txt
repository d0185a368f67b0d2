ftmr_add_test(NAME test_analysis
  SOURCES
    fault_tolerance_test.cpp
    min_thrust_test.cpp
    worst_case_torque_test.cpp
    tilt_sweep_test.cpp
    alloc_free_test.cpp
    # --- tests of the "design" helper (attainable torque set) go below this line ---
    attainable_set_test.cpp
  LIBS ftmr::analysis
  ALLOC_COUNTER)
