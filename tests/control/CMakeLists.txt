ftmr_add_test(NAME test_control
  SOURCES ndi_ftc_test.cpp closed_loop_test.cpp alloc_free_test.cpp healthy_flight_test.cpp
  LIBS ftmr::control
  ALLOC_COUNTER)

# Limit-aware thrust allocation of the NDI FTC, checked against a brute-force box minimisation.
ftmr_add_test(NAME test_control_allocation
  SOURCES thrust_allocation_test.cpp
  LIBS ftmr::control
  ALLOC_COUNTER)
