# bm_baselines: planner vs predictive governor per control period on the same recorded flight (like
# for like), and one period of the authors' one-step reference governor per input set and method.
ftmr_add_benchmark(NAME bm_baselines SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_baselines.cpp LIBS ftmr::baselines)
