ftmr_add_benchmark(NAME bm_alloc SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_alloc.cpp LIBS ftmr::analysis)
