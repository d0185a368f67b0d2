# The module graph is enforced by the include roots of cmake/FtmrModule.cmake. Each test compiles
# (-fsyntax-only, check_include.cmake) a probe file with the include directories a module offers
# to its own sources and to whoever links it (INTERFACE_INCLUDE_DIRECTORIES, transitive).

# ftmr_boundary_test(<module> PASS|FAIL <header>): the probe includes <header>. A PASS header is
# added to the module's own-headers probe (ftmr_boundary_headers, called last): one parse of the
# common headers (Eigen) per module instead of one per header (CI's time budget).
function(ftmr_boundary_test mod expect header)
  if(expect STREQUAL "PASS")
    set_property(GLOBAL APPEND PROPERTY FTMR_BOUNDARY_ACCEPTS_${mod} ${header})
    return()
  endif()
  string(MAKE_C_IDENTIFIER "${mod}_${header}" id)
  set(probe ${CMAKE_CURRENT_BINARY_DIR}/probe_${id}.cpp)
  file(CONFIGURE OUTPUT ${probe} CONTENT "#include \"${header}\"\n")
  if(expect STREQUAL "FAIL")
    set(verb rejects)
  else()
    set(verb accepts)
  endif()
  add_test(NAME boundaries:${mod}:${verb}:${header}
    COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER}
            "-DINCLUDES=$<JOIN:$<TARGET_PROPERTY:ftmr_${mod},INTERFACE_INCLUDE_DIRECTORIES>,|>"
            -DPROBE=${probe} -DHEADER=${header} -DEXPECT=${expect}
            -DSOURCE_INCLUDE=${PROJECT_SOURCE_DIR}/include
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include.cmake)
endfunction()

# ftmr_boundary_headers(<module>): every public header of the module, and every header
# ftmr_boundary_test(<module> PASS ...) named, compiles in the module's context (a header only
# tests include would otherwise escape the check the library build makes).
function(ftmr_boundary_headers mod)
  file(GLOB headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/include/ftmr/${mod}/*.hpp)
  get_property(accepted GLOBAL PROPERTY FTMR_BOUNDARY_ACCEPTS_${mod})
  set(content "")
  foreach(h IN LISTS headers accepted)
    if(NOT EXISTS ${PROJECT_SOURCE_DIR}/include/${h})
      message(FATAL_ERROR "boundary test of ${mod}: ${h} does not exist under include/")
    endif()
    string(APPEND content "#include \"${h}\"\n")
  endforeach()
  set(probe ${CMAKE_CURRENT_BINARY_DIR}/probe_${mod}_headers.cpp)
  file(CONFIGURE OUTPUT ${probe} CONTENT "${content}")
  add_test(NAME boundaries:${mod}:own_and_accepted_headers
    COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER}
            "-DINCLUDES=$<JOIN:$<TARGET_PROPERTY:ftmr_${mod},INTERFACE_INCLUDE_DIRECTORIES>,|>"
            -DPROBE=${probe} -DHEADER=ftmr/${mod}/*.hpp -DEXPECT=PASS
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_include.cmake)
endfunction()


# The order core <- sim <- planner <- control <- scenario: downward includes resolve ...
ftmr_boundary_test(planner PASS ftmr/sim/simulator.hpp)
ftmr_boundary_test(control PASS ftmr/planner/planner.hpp)
ftmr_boundary_test(scenario PASS ftmr/baselines/reference_governor.hpp)
ftmr_boundary_test(baselines PASS ftmr/control/ndi_ftc.hpp)
ftmr_boundary_test(scenario PASS ftmr/pathplan/rrt_star.hpp)
# ... upward and sideways ones do not.
ftmr_boundary_test(planner FAIL ftmr/scenario/run.hpp)
ftmr_boundary_test(planner FAIL ftmr/control/ndi_ftc.hpp)
ftmr_boundary_test(sim FAIL ftmr/planner/planner.hpp)
ftmr_boundary_test(core FAIL ftmr/sim/dynamics.hpp)
ftmr_boundary_test(control FAIL ftmr/scenario/run.hpp)
ftmr_boundary_test(analysis FAIL ftmr/planner/planner.hpp)
ftmr_boundary_test(optim FAIL ftmr/baselines/reference_governor.hpp)
ftmr_boundary_test(baselines FAIL ftmr/optim/phi_pe_optimiser.hpp)
ftmr_boundary_test(pathplan FAIL ftmr/scenario/scenarios.hpp)
ftmr_boundary_test(pathplan FAIL ftmr/planner/planner.hpp)
# io sits on top: it sees analysis and optim (and what they link), never the other way round.
ftmr_boundary_test(io PASS ftmr/optim/failed_quad_study.hpp)
ftmr_boundary_test(analysis FAIL ftmr/io/output.hpp)
ftmr_boundary_test(optim FAIL ftmr/io/cli.hpp)
# equilibrium sits on analysis and optim (positive-kernel LP, theta_PE = 0 reference), under io.
ftmr_boundary_test(equilibrium PASS ftmr/analysis/fault_tolerance.hpp)
ftmr_boundary_test(equilibrium PASS ftmr/optim/phi_pe_optimiser.hpp)
ftmr_boundary_test(equilibrium FAIL ftmr/io/cli.hpp)
ftmr_boundary_test(equilibrium FAIL ftmr/scenario/run.hpp)
ftmr_boundary_test(analysis FAIL ftmr/equilibrium/hover_after_failure.hpp)
ftmr_boundary_test(optim FAIL ftmr/equilibrium/hover_model.hpp)
ftmr_boundary_test(io PASS ftmr/equilibrium/hover_after_failure.hpp)
# import sits on core only (tinyxml2 and toml++ private); io sees it, core and the analysis stack do not.
ftmr_boundary_test(import PASS ftmr/core/airframe_io.hpp)
ftmr_boundary_test(import FAIL ftmr/sim/dynamics.hpp)
ftmr_boundary_test(import FAIL ftmr/io/cli.hpp)
ftmr_boundary_test(core FAIL ftmr/import/px4_params.hpp)
ftmr_boundary_test(analysis FAIL ftmr/import/convert.hpp)
ftmr_boundary_test(io PASS ftmr/import/consistency.hpp)

# Last: the own-headers probes also hold the PASS headers collected above.
foreach(mod core solvers sim planner control analysis optim equilibrium baselines pathplan scenario io import)
  ftmr_boundary_headers(${mod})
endforeach()
