# ftmr_optim: offline optimisation on top of the planner (optimal phi_PE, PSMP amplitude,
# ASMP horizon). Ipopt and NLopt are private: no solver header appears in include/ftmr/optim.
add_library(ftmr_optim
  maxmin_1d.cpp
  maxmin_1d_ipopt.cpp
  maxmin_1d_nlopt.cpp
  phi_pe_optimiser.cpp
  psmp_amplitude.cpp
)
add_library(ftmr::optim ALIAS ftmr_optim)
target_link_libraries(ftmr_optim PUBLIC ftmr::planner PRIVATE NLopt::nlopt PkgConfig::IPOPT ftmr_warnings)
target_compile_definitions(ftmr_optim PRIVATE HAVE_CSTDDEF)
target_compile_features(ftmr_optim PUBLIC cxx_std_17)
