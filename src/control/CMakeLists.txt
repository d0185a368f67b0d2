# ---- control: NDI fault-tolerant controller (PD/SMC/BSC) and the offline closed-loop runner.
add_library(ftmr_control
  ndi_ftc.cpp
  closed_loop.cpp
)
add_library(ftmr::control ALIAS ftmr_control)
target_link_libraries(ftmr_control PUBLIC ftmr::core ftmr::planner ftmr::sim PRIVATE ftmr_warnings)
target_compile_features(ftmr_control PUBLIC cxx_std_17)
