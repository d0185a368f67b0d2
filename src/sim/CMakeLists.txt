# ftmr_sim: 12-state faulty-multirotor simulator, recorder (Eigen only).
ftmr_add_module(NAME sim
  SOURCES
    dynamics.cpp
    simulator.cpp
    rotor_drag.cpp
    recorder.cpp
    step_cost.cpp
  DEPS ftmr::core)
