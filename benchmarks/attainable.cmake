# bm_attainable: attainable torque set T(m g) (box-edge crossings + CGAL hull) and its tilt sweep.
ftmr_add_benchmark(NAME bm_attainable SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bm_attainable.cpp LIBS ftmr::analysis)
