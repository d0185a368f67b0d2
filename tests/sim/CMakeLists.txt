ftmr_add_test(NAME test_sim
  SOURCES dynamics_test.cpp simulator_test.cpp recorder_test.cpp rotor_drag_test.cpp step_cost_test.cpp
  LIBS ftmr::sim
  ALLOC_COUNTER)
