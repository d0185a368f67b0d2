# ftmr_pathplan: offline RRT* waypoint planning in a 2-D rectangle field (OMPL 1.5). rrt_star.cpp
# is the only OMPL translation unit; OMPL has no imported target (variables only:
# OMPL_INCLUDE_DIRS, OMPL_LIBRARIES), its headers are private and SYSTEM (no warnings from them).
find_package(ompl REQUIRED)
add_library(ftmr_pathplan rrt_star.cpp)
add_library(ftmr::pathplan ALIAS ftmr_pathplan)
target_include_directories(ftmr_pathplan SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ftmr_pathplan PUBLIC ftmr::core PRIVATE ${OMPL_LIBRARIES} ftmr_warnings)
target_compile_features(ftmr_pathplan PUBLIC cxx_std_17)
