# hover-after-failure: controllable / still / spinning hover or none after any failure set of any
# airframe (ftmr_equilibrium).
if(TARGET ftmr_equilibrium)
  add_executable(hover-after-failure ${CMAKE_CURRENT_SOURCE_DIR}/hover-after-failure.cpp)
  target_link_libraries(hover-after-failure PRIVATE ftmr::io ftmr::equilibrium ftmr_warnings)
  target_compile_definitions(hover-after-failure PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")
endif()
