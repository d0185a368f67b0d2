# ftmr_solvers: the one NLopt wrapper (NloptSolver, result names). NLopt is private: no NLopt header
# appears in include/ftmr/solvers, so the modules using it (analysis, optim, baselines,
# equilibrium) link NLopt only through this target.
ftmr_add_module(NAME solvers
  SOURCES
    nlopt_solver.cpp
  PRIVATE_DEPS NLopt::nlopt)
