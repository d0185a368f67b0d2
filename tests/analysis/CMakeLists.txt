ftmr_add_test(NAME test_analysis
  SOURCES
    fault_tolerance_test.cpp
    min_thrust_test.cpp
    worst_case_torque_test.cpp
    tilt_sweep_test.cpp
    alloc_free_test.cpp
    # --- tests of the "design" helper (attainable torque set) go below this line ---
    attainable_set_test.cpp
  LIBS ftmr::analysis)
# alloc_free_test.cpp counts malloc calls of the statically linked libraries (Eigen uses malloc).
target_link_options(test_analysis PRIVATE -Wl,--wrap=malloc)
