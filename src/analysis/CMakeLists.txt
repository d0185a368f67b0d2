# ftmr_analysis: fault-tolerance analysis of any airframe (Giribet et al.).
# CGAL is confined to fault_tolerance.cpp (exact LP) and attainable_set.cpp (hull); NLopt to
# worst_case_torque.cpp. No public header includes either.
add_library(ftmr_analysis
  fault_tolerance.cpp
  min_thrust.cpp
  worst_case_torque.cpp
  symmetric_hexagon.cpp
  tilt_sweep.cpp
  tilt_design.cpp
  # --- sources of the "design" helper (attainable torque set) go below this line ---
  attainable_set.cpp
)
add_library(ftmr::analysis ALIAS ftmr_analysis)
target_link_libraries(ftmr_analysis PUBLIC ftmr::core PRIVATE CGAL::CGAL NLopt::nlopt ftmr_warnings)
target_compile_features(ftmr_analysis PUBLIC cxx_std_17)
