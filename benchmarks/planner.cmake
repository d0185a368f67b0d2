ftmr_add_benchmark(NAME bm_planner SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_planner.cpp LIBS ftmr::planner)
