# ---- sim: 12-state faulty-multirotor simulator (Eigen only), recorder.
add_library(ftmr_sim
  dynamics.cpp
  simulator.cpp
  recorder.cpp
)
add_library(ftmr::sim ALIAS ftmr_sim)
target_link_libraries(ftmr_sim PUBLIC ftmr::core PRIVATE ftmr_warnings)
