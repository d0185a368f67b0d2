# ftmr_equilibrium: hover after rotor failure for any airframe and failure set (controllable,
# still, spinning hover or none). Ipopt is confined to hover_nlp_ipopt.cpp, NLopt (through
# ftmr::solvers) to hover_nlp_nlopt.cpp; the positive-kernel LP comes from ftmr::analysis (CGAL stays there), the
# theta_PE = 0 comparison from ftmr::optim. No public header includes a solver header.
ftmr_add_module(NAME equilibrium
  SOURCES
    hover_model.cpp
    scan_lp.cpp
    hover_nlp.cpp
    hover_nlp_ipopt.cpp
    hover_nlp_nlopt.cpp
    hover_after_failure.cpp
    drag_hover.cpp
    verdict_robustness.cpp
    airframe_summary.cpp
    recovery.cpp
  DEPS ftmr::analysis ftmr::optim
  PRIVATE_DEPS ftmr::solvers PkgConfig::IPOPT)
target_compile_definitions(ftmr_equilibrium PRIVATE HAVE_CSTDDEF)
