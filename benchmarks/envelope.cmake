ftmr_add_benchmark(NAME bm_envelope SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_envelope.cpp LIBS ftmr::scenario ftmr::core)
