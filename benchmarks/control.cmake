ftmr_add_benchmark(NAME bm_control SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_control.cpp LIBS ftmr::control)
