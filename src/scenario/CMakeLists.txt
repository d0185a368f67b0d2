# ftmr_scenario: the simulation scenarios of Nam et al. Section 5 (I hover Monte Carlo, I-2
# initial-condition grid + comparison with the authors' data, II waypoint, III obstacles) on top
# of the closed-loop runner (ftmr::optim PUBLIC: run.hpp holds ReferenceGovernorOptions, the
# governor baseline of scenario III; NLopt stays private to ftmr_optim); scenario III can plan its waypoints with RRT* (ftmr::pathplan, PUBLIC:
# scenarios.hpp returns its PathReport; OMPL itself stays private to ftmr_pathplan). nlohmann_json
# (header only) is private to upstream.cpp, toml++ to the scenario-file loader scenario_file.cpp.
add_library(ftmr_scenario
  run.cpp
  spec.cpp
  scenario_file.cpp
  scenarios.cpp
  scenario.cpp
  published.cpp
  upstream.cpp
)
add_library(ftmr::scenario ALIAS ftmr_scenario)
target_link_libraries(ftmr_scenario
  PUBLIC ftmr::core ftmr::pathplan ftmr::optim
  PRIVATE ftmr_warnings nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus Threads::Threads)
target_compile_features(ftmr_scenario PUBLIC cxx_std_17)
