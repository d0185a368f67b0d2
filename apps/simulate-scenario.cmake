# simulate-scenario: scenarios I, I-2, II, III of Nam et al. Section 5 (ftmr_scenario).
if(TARGET ftmr::scenario)
  add_executable(simulate-scenario ${CMAKE_CURRENT_SOURCE_DIR}/simulate-scenario.cpp)
  target_link_libraries(simulate-scenario PRIVATE ftmr::scenario ftmr::core CLI11::CLI11
                        nlohmann_json::nlohmann_json ftmr_warnings)
  target_compile_definitions(simulate-scenario PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")
endif()
