ftmr_add_test(NAME test_planner
  SOURCES
    test_fixtures.cpp
    quad_fault_model_test.cpp
    periodic_equilibrium_test.cpp
    asmp_psmp_test.cpp
    inverse_dynamics_test.cpp
    alloc_free_test.cpp
    planner_test.cpp psmp_direction_test.cpp
  LIBS ftmr::planner ftmr::sim
  ALLOC_COUNTER)
