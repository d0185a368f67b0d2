# ftmr_baselines: comparison baselines of the paper, on top of the planner's fault model: the
# reference governor of Nam et al. Section 5.3 (their ref. [26]). NLopt comes through ftmr::solvers: no solver
# header appears in include/ftmr/baselines.
ftmr_add_module(NAME baselines
  SOURCES reference_governor.cpp
  DEPS ftmr::planner
  PRIVATE_DEPS ftmr::solvers)
