# import-airframe: PX4 parameters / Gazebo SDF -> airframe TOML, and the consistency check
# between them (ftmr_import, docs/importers.md).
if(TARGET ftmr_import)
  add_executable(import-airframe ${CMAKE_CURRENT_SOURCE_DIR}/import-airframe.cpp)
  target_link_libraries(import-airframe PRIVATE ftmr::io ftmr::import ftmr_warnings)
endif()
