# ftmr_analysis: fault-tolerance analysis of any airframe (Giribet et al.).
# CGAL is confined to fault_tolerance.cpp (exact LP) and attainable_set.cpp (hull); NLopt is used
# through ftmr::solvers (worst_case_torque.cpp). No public header includes either.
ftmr_add_module(NAME analysis
  SOURCES
    fault_tolerance.cpp
    min_thrust.cpp
    worst_case_torque.cpp
    symmetric_hexagon.cpp
    tilt_sweep.cpp
    tilt_design.cpp
    # --- sources of the "design" helper (attainable torque set) go below this line ---
    attainable_set.cpp
  DEPS ftmr::core
  PRIVATE_DEPS CGAL::CGAL ftmr::solvers)
