# ftmr_baselines: comparison baselines of the paper, on top of the planner's fault model: the
# reference governor of Nam et al. Section 5.3 (their ref. [26]) as the authors coded it, and the
# predictive governor (predictive_governor.hpp: the closed loop of control/ as its model). NLopt comes through ftmr::solvers: no solver
# header appears in include/ftmr/baselines.
ftmr_add_module(NAME baselines
  SOURCES reference_governor.cpp predictive_governor.cpp
  DEPS ftmr::control
  PRIVATE_DEPS ftmr::solvers)
