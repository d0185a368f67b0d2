ftmr_add_test(NAME test_planner
  SOURCES
    test_fixtures.cpp
    quad_fault_model_test.cpp
    periodic_equilibrium_test.cpp
    asmp_psmp_test.cpp
    inverse_dynamics_test.cpp
    alloc_free_test.cpp
    horizon_search_test.cpp
    planner_test.cpp psmp_direction_test.cpp numerical_safety_test.cpp
  # ftmr::control: the closed-loop cases fly the planner with the NDI FTC (a fixture here).
  LIBS ftmr::planner ftmr::control
  ALLOC_COUNTER)
