ftmr_add_benchmark(NAME bm_sim SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_sim.cpp LIBS ftmr::sim)
