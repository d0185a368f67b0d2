ftmr_add_test(NAME test_optim
  SOURCES
    maxmin_1d_test.cpp
    phi_pe_optimiser_test.cpp
    psmp_amplitude_test.cpp
  LIBS ftmr::optim)
