# ftmr_pathplan: offline RRT* waypoint planning in a 2-D rectangle field (OMPL 1.5). rrt_star.cpp
# is the only OMPL translation unit; OMPL has no imported target (variables only:
# OMPL_INCLUDE_DIRS, OMPL_LIBRARIES), its headers are private and SYSTEM (no warnings from them).
find_package(ompl REQUIRED)
ftmr_add_module(NAME pathplan
  SOURCES rrt_star.cpp
  DEPS ftmr::core
  PRIVATE_DEPS ${OMPL_LIBRARIES})
target_include_directories(ftmr_pathplan SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
