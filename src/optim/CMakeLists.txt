# ftmr_optim: offline optimisation on top of the planner (optimal phi_PE, PSMP amplitude,
# ASMP horizon). Ipopt is private and NLopt comes through ftmr::solvers: no solver header appears
# in include/ftmr/optim.
ftmr_add_module(NAME optim
  SOURCES
    maxmin_1d.cpp
    maxmin_1d_ipopt.cpp
    maxmin_1d_nlopt.cpp
    phi_pe_optimiser.cpp
    psmp_amplitude.cpp
    failed_quad_study.cpp
    vehicle_defaults.cpp
  DEPS ftmr::planner
  PRIVATE_DEPS ftmr::solvers PkgConfig::IPOPT)
target_compile_definitions(ftmr_optim PRIVATE HAVE_CSTDDEF)
