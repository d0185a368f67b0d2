ftmr_add_test(NAME test_optim
  SOURCES
    maxmin_1d_test.cpp
    phi_pe_optimiser_test.cpp
    psmp_amplitude_test.cpp
    vehicle_defaults_test.cpp
  LIBS ftmr::optim)

# CLI tests: run the built optimise-phiPE binary (apps/optimise-phiPE.cmake).
if(TARGET optimise-phiPE)
  set(_cli $<TARGET_FILE:optimise-phiPE>)
  set(_af ${FTMR_DATA_DIR}/airframes)
  # JSON with the required keys and no NaN (checked by a CMake script on the captured output).
  add_test(NAME optimise-phiPE:json_table1
    COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} -DARGS=--airframe\;${_af}/quadrotor_paper.toml\;--json
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_json.cmake)
  add_test(NAME optimise-phiPE:json_travel_time_ipopt
    COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
            -DARGS=--airframe\;${_af}/quadrotor_paper.toml\;--json\;--solver\;ipopt\;--travel-time\;30\;--failed-rotor\;1
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_json.cmake)
  add_test(NAME optimise-phiPE:json_x_layout
    COMMAND ${CMAKE_COMMAND} -DCLI=${_cli} -DARGS=--airframe\;${_af}/quadrotor_paper_x.toml\;--json\;--failed-rotor\;2
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_json.cmake)
  # 2 F_max < m g with a PE on [4.84, 38.60] deg (tests/planner/data/heavy_quadrotor.toml): the
  # study runs, the range starts above 0, the paper's range is null with a reason.
  add_test(NAME optimise-phiPE:json_heavy_quadrotor
    COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
            -DARGS=--airframe\;${CMAKE_CURRENT_SOURCE_DIR}/../planner/data/heavy_quadrotor.toml\;--json\;--phi-pe\;20
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_json.cmake)
  add_test(NAME optimise-phiPE:csv_plot
    COMMAND ${CMAKE_COMMAND} -DCLI=${_cli}
            -DARGS=--airframe\;${_af}/quadrotor_paper.toml\;--json\;--plot\;--out\;${CMAKE_CURRENT_BINARY_DIR}/cli_out
            -DEXPECT_FILE=${CMAKE_CURRENT_BINARY_DIR}/cli_out/phi_pe_sweep.csv
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_json.cmake)
  # Bad inputs: non-zero exit and a message naming the flag / file.
  add_test(NAME optimise-phiPE:bad_phi_pe COMMAND ${_cli} --airframe ${_af}/quadrotor_paper.toml --phi-pe 70)
  set_tests_properties(optimise-phiPE:bad_phi_pe PROPERTIES WILL_FAIL TRUE)
  add_test(NAME optimise-phiPE:bad_phi_pe_msg COMMAND ${_cli} --airframe ${_af}/quadrotor_paper.toml --phi-pe 70)
  set_tests_properties(optimise-phiPE:bad_phi_pe_msg PROPERTIES PASS_REGULAR_EXPRESSION "--phi-pe: expected within the allowable range")
  add_test(NAME optimise-phiPE:bad_rotor COMMAND ${_cli} --airframe ${_af}/quadrotor_paper.toml --failed-rotor 5)
  set_tests_properties(optimise-phiPE:bad_rotor PROPERTIES WILL_FAIL TRUE)
  add_test(NAME optimise-phiPE:bad_rotor_msg COMMAND ${_cli} --airframe ${_af}/quadrotor_paper.toml --failed-rotor 5)
  set_tests_properties(optimise-phiPE:bad_rotor_msg PROPERTIES PASS_REGULAR_EXPRESSION "--failed-rotor: unknown rotor 5: the airframe has rotors 1..4")
  add_test(NAME optimise-phiPE:not_symmetric COMMAND ${_cli} --airframe ${_af}/px4_iris.toml)
  set_tests_properties(optimise-phiPE:not_symmetric PROPERTIES WILL_FAIL TRUE)
  add_test(NAME optimise-phiPE:not_symmetric_msg COMMAND ${_cli} --airframe ${_af}/px4_iris.toml)
  set_tests_properties(optimise-phiPE:not_symmetric_msg PROPERTIES PASS_REGULAR_EXPRESSION "px4_iris.toml.*not a symmetric quadrotor")
  add_test(NAME optimise-phiPE:hexacopter COMMAND ${_cli} --airframe ${_af}/hexacopter_paper.toml)
  set_tests_properties(optimise-phiPE:hexacopter PROPERTIES WILL_FAIL TRUE)
  add_test(NAME optimise-phiPE:missing_file COMMAND ${_cli} --airframe ${_af}/no_such_file.toml)
  set_tests_properties(optimise-phiPE:missing_file PROPERTIES WILL_FAIL TRUE)
  add_test(NAME optimise-phiPE:missing_file_msg COMMAND ${_cli} --airframe ${_af}/no_such_file.toml)
  set_tests_properties(optimise-phiPE:missing_file_msg PROPERTIES PASS_REGULAR_EXPRESSION "--airframe: .*no_such_file.toml")
  add_test(NAME optimise-phiPE:cannot_hover COMMAND ${_cli} --airframe ${CMAKE_CURRENT_SOURCE_DIR}/data/weak_quadrotor.toml)
  set_tests_properties(optimise-phiPE:cannot_hover PROPERTIES WILL_FAIL TRUE)
  add_test(NAME optimise-phiPE:cannot_hover_msg COMMAND ${_cli} --airframe ${CMAKE_CURRENT_SOURCE_DIR}/data/weak_quadrotor.toml)
  set_tests_properties(optimise-phiPE:cannot_hover_msg PROPERTIES PASS_REGULAR_EXPRESSION "hover")
  add_test(NAME optimise-phiPE:bad_solver COMMAND ${_cli} --airframe ${_af}/quadrotor_paper.toml --solver cplex)
  set_tests_properties(optimise-phiPE:bad_solver PROPERTIES WILL_FAIL TRUE)
endif()
