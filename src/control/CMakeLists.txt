# ---- control: NDI fault-tolerant controller (PD/SMC/BSC) and the offline closed-loop runner.
# Eigen only, so its sources are part of ftmr_core; ftmr::control names it.
target_sources(ftmr_core PRIVATE
  ndi_ftc.cpp
  closed_loop.cpp
)
add_library(ftmr::control ALIAS ftmr_core)
