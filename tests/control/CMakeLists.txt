ftmr_add_test(NAME test_control
  SOURCES ndi_ftc_test.cpp closed_loop_test.cpp alloc_free_test.cpp
  LIBS ftmr::control)
# alloc_free_test.cpp counts malloc calls of the statically linked libraries (Eigen uses malloc).
target_link_options(test_control PRIVATE -Wl,--wrap=malloc)
