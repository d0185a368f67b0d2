# ftmr_planner: periodic equilibrium, ASMP/PSMP reference generation, real-time planner (Eigen only).
ftmr_add_module(NAME planner
  SOURCES
    quad_fault_model.cpp
    periodic_equilibrium.cpp
    inverse_dynamics.cpp
    asmp.cpp
    psmp.cpp
    planner.cpp
  DEPS ftmr::sim)
