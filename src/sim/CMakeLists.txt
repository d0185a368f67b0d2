# ---- sim: 12-state faulty-multirotor simulator, recorder. Eigen only, so its sources are part of
# ftmr_core (targets split only where a third-party dependency enters); ftmr::sim names it.
target_sources(ftmr_core PRIVATE
  dynamics.cpp
  simulator.cpp
  recorder.cpp
)
add_library(ftmr::sim ALIAS ftmr_core)
