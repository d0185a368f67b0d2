# ftmr_scenario: the simulation scenarios of Nam et al. Section 5 (I hover Monte Carlo, I-2
# initial-condition grid + comparison with the authors' data, II waypoint, III obstacles) on top
# of the closed-loop runner (ftmr::control, which brings planner, sim and core); ftmr::baselines
# PUBLIC: run.hpp holds ReferenceGovernorOptions, the governor baseline of scenario III (NLopt
# stays private to ftmr_baselines); scenario III can plan its waypoints with RRT* (ftmr::pathplan,
# PUBLIC: scenarios.hpp returns its PathReport; OMPL itself stays private to ftmr_pathplan).
# ftmr::optim PUBLIC: spec.hpp holds the ThrustMargin of the vehicle-derived PSMP amplitude and
# vehicle_values.hpp reports optim's VehicleDefaults (optimal phi_PE, horizon, amplitude).
# nlohmann_json (header only) is private to upstream.cpp, toml++ to the scenario-file loader.
ftmr_add_module(NAME scenario
  SOURCES
    run.cpp
    spec.cpp
    scenario_file.cpp
    scenarios.cpp
    scenario.cpp
    published.cpp
    upstream.cpp
    work.cpp
    vehicle_values.cpp
    envelope.cpp
  DEPS ftmr::control ftmr::baselines ftmr::pathplan ftmr::optim
  PRIVATE_DEPS nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus Threads::Threads)
