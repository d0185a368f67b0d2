# bm_baselines: one reference-governor period (two NLopt solves), per input set and method.
ftmr_add_benchmark(NAME bm_baselines SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_baselines.cpp LIBS ftmr::baselines)
