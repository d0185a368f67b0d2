# ftmr-report: JSON summary of every airframe preset (effectiveness, conditioning, single failures).
add_executable(ftmr-report ${CMAKE_CURRENT_SOURCE_DIR}/ftmr-report.cpp)
target_link_libraries(ftmr-report PRIVATE ftmr::io ftmr_warnings)
target_compile_definitions(ftmr-report PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")

if(FTMR_BUILD_TESTS)
  # Smoke tests: the shipped presets produce a report file; a bad file or directory exits non-zero.
  add_test(NAME ftmr-report:presets
    COMMAND ftmr-report --out ${CMAKE_CURRENT_BINARY_DIR}/ftmr-report-presets.json)
  add_test(NAME ftmr-report:bad_file
    COMMAND ftmr-report --airframes ${PROJECT_SOURCE_DIR}/tests/core/bad_airframes)
  set_tests_properties(ftmr-report:bad_file PROPERTIES WILL_FAIL TRUE)
  add_test(NAME ftmr-report:bad_dir COMMAND ftmr-report --airframes ${CMAKE_CURRENT_BINARY_DIR}/no_such_dir)
  set_tests_properties(ftmr-report:bad_dir PROPERTIES WILL_FAIL TRUE)
endif()
