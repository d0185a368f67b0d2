ftmr_add_test(NAME test_planner
  SOURCES
    test_fixtures.cpp
    quad_fault_model_test.cpp
    periodic_equilibrium_test.cpp
    asmp_psmp_test.cpp
    inverse_dynamics_test.cpp
    alloc_free_test.cpp
    planner_test.cpp psmp_direction_test.cpp
  LIBS ftmr::planner ftmr::sim)
# alloc_free_test.cpp counts malloc calls of the statically linked libraries (Eigen uses malloc).
target_link_options(test_planner PRIVATE -Wl,--wrap=malloc)
