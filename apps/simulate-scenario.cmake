# simulate-scenario: scenarios I, I-2, II, III of Nam et al. Section 5 (ftmr_scenario).
if(TARGET ftmr::scenario)
  add_executable(simulate-scenario ${CMAKE_CURRENT_SOURCE_DIR}/simulate-scenario.cpp)
  target_link_libraries(simulate-scenario PRIVATE ftmr::scenario ftmr::core CLI11::CLI11
                        nlohmann_json::nlohmann_json ftmr_warnings)
  target_compile_definitions(simulate-scenario PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")
endif()

if(FTMR_BUILD_TESTS AND TARGET simulate-scenario)
  # Smoke test: scenario II with PD reaches the safe zone with the planner (JSON on stdout).
  add_test(NAME simulate-scenario:II_PD
    COMMAND simulate-scenario --scenario II --controller PD --duration 45 --json
            --out ${CMAKE_CURRENT_BINARY_DIR}/simulate-scenario-II)
  set_tests_properties(simulate-scenario:II_PD PROPERTIES
    PASS_REGULAR_EXPRESSION "\"inside_at_end\": true")
  # Bad input: the message names the flag (the exit status is 2, see main()).
  foreach(case "scenario;--scenario;IV" "controller;--controller;XYZ" "runs;--runs;0"
               "grid_step;--grid-step;0" "airframe;--airframe;/nonexistent/airframe.toml"
               "waypoints;--waypoints;foo")
    list(GET case 0 name)
    list(GET case 1 flag)
    list(GET case 2 value)
    if(name STREQUAL "grid_step")
      set(extra --scenario I-2)
    elseif(name STREQUAL "waypoints")
      set(extra --scenario III)
    else()
      set(extra)
    endif()
    add_test(NAME simulate-scenario:bad_${name} COMMAND simulate-scenario ${extra} ${flag} ${value})
    set_tests_properties(simulate-scenario:bad_${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "error: ${flag}")
    # PASS_REGULAR_EXPRESSION ignores the exit status: check the non-zero exit separately.
    add_test(NAME simulate-scenario:bad_${name}_exit COMMAND simulate-scenario ${extra} ${flag} ${value})
    set_tests_properties(simulate-scenario:bad_${name}_exit PROPERTIES WILL_FAIL TRUE)
  endforeach()
  # Scenario III with PD: the planner reaches the safe zone and touches no obstacle (Table 4: 0 %).
  add_test(NAME simulate-scenario:III_PD
    COMMAND simulate-scenario --scenario III --controller PD --duration 110 --json)
  set_tests_properties(simulate-scenario:III_PD PROPERTIES
    PASS_REGULAR_EXPRESSION "\"collided\": false,[^}]*\"inside_at_end\": true")
  # Scenario III with RRT* waypoints (OMPL, seed 1, planning inflation 2 m) and PD: reaches the
  # safe zone without touching an obstacle (tests/scenario checks the same in the library).
  add_test(NAME simulate-scenario:III_PD_rrtstar
    COMMAND simulate-scenario --scenario III --controller PD --waypoints rrtstar --rrt-seed 1 --duration 130 --json)
  set_tests_properties(simulate-scenario:III_PD_rrtstar PROPERTIES
    PASS_REGULAR_EXPRESSION "\"collided\": false,[^}]*\"inside_at_end\": true")
endif()

if(FTMR_BUILD_TESTS AND TARGET simulate-scenario)
  # Scenario III planner vs reference governor (Table 4), 2 short runs: the table is printed as
  # JSON with finite figures (no timing value is checked: machine-dependent).
  add_test(NAME simulate-scenario:III_compare_governor
    COMMAND simulate-scenario --scenario III --compare-governor --runs 2 --noise-seed 3 --duration 20 --json)
  set_tests_properties(simulate-scenario:III_compare_governor PROPERTIES
    PASS_REGULAR_EXPRESSION "\"governor\": {[^}]*\"compute_calls\": 4002"
    FAIL_REGULAR_EXPRESSION "null|NaN")
  add_test(NAME simulate-scenario:bad_governor_set
    COMMAND simulate-scenario --scenario III --compare-governor --governor-set foo)
  set_tests_properties(simulate-scenario:bad_governor_set PROPERTIES PASS_REGULAR_EXPRESSION "error: --governor-set")
endif()
