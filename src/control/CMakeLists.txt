# ftmr_control: NDI fault-tolerant controller (PD/SMC/BSC) and the offline closed-loop runner
# (Eigen only; the planner's reference and fault model, the simulator through ftmr::planner).
ftmr_add_module(NAME control
  SOURCES
    ndi_ftc.cpp
    closed_loop.cpp
    healthy_flight.cpp
  DEPS ftmr::planner)
