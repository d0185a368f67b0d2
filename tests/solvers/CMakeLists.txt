ftmr_add_test(NAME test_solvers
  SOURCES
    nlopt_solver_test.cpp
  LIBS ftmr::solvers)
