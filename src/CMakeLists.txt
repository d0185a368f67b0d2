# One target per module, ftmr_<module> (cmake/FtmrModule.cmake); each folder's CMakeLists.txt lists
# its sources and the modules it links.
foreach(mod core solvers import sim planner control analysis optim equilibrium baselines pathplan scenario io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
