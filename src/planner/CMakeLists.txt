# ftmr_planner: periodic equilibrium, ASMP/PSMP reference generation, real-time planner.
# Eigen only (through ftmr::core); no heavy dependencies.
add_library(ftmr_planner
  quad_fault_model.cpp
  periodic_equilibrium.cpp
  asmp.cpp
  psmp.cpp
  planner.cpp
)
add_library(ftmr::planner ALIAS ftmr_planner)
target_link_libraries(ftmr_planner PUBLIC ftmr::core PRIVATE ftmr_warnings)
target_compile_features(ftmr_planner PUBLIC cxx_std_17)
