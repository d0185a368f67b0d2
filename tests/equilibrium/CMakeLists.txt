# Tests of the equilibrium module (hover after failure). The simulation re-checks use ftmr::sim
# (sim/dynamics.hpp), the theta_PE = 0 reference ftmr::optim.
ftmr_add_test(NAME test_equilibrium
  SOURCES
    hover_model_test.cpp
    hover_nlp_test.cpp
    hover_after_failure_test.cpp
    recheck_test.cpp
    drag_hover_test.cpp
    verdict_robustness_test.cpp
    octo_cox_test.cpp
  LIBS ftmr::equilibrium ftmr::sim ftmr::optim)

# Recoverability after the failure (equilibrium/recovery.hpp), cross-checked by simulation.
ftmr_add_test(NAME test_equilibrium_recovery
  SOURCES recovery_test.cpp
  LIBS ftmr::equilibrium ftmr::sim)
