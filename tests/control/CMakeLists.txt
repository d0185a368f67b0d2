ftmr_add_test(NAME test_control
  SOURCES ndi_ftc_test.cpp closed_loop_test.cpp alloc_free_test.cpp healthy_flight_test.cpp
  LIBS ftmr::control
  ALLOC_COUNTER)
