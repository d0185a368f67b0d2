ftmr_add_test(NAME test_equilibrium
  SOURCES
    explore_test.cpp
  LIBS ftmr::equilibrium ftmr::sim)
