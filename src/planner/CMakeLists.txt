# ---- planner: periodic equilibrium, ASMP/PSMP reference generation, real-time planner.
# Eigen only, so its sources are part of ftmr_core; ftmr::planner names it.
target_sources(ftmr_core PRIVATE
  quad_fault_model.cpp
  periodic_equilibrium.cpp
  inverse_dynamics.cpp
  asmp.cpp
  psmp.cpp
  planner.cpp
)
add_library(ftmr::planner ALIAS ftmr_core)
