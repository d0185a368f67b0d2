ftmr_add_test(NAME test_pathplan
  SOURCES rrt_star_test.cpp
  LIBS ftmr::pathplan)
