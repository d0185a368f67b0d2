# bm_optim: phi_PE solves (Ipopt, NLopt SLSQP / COBYLA) and the PSMP amplitude search.
ftmr_add_benchmark(NAME bm_optim SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_optim.cpp LIBS ftmr::optim)
