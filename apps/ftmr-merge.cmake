# ftmr-merge: combines the shard files of a sharded verify-envelope sweep (io/envelope_io.hpp);
# end-to-end tests in tests/apps/verify_envelope_test.cpp.
if(TARGET ftmr::scenario)
  add_executable(ftmr-merge ${CMAKE_CURRENT_SOURCE_DIR}/ftmr-merge.cpp)
  target_link_libraries(ftmr-merge PRIVATE ftmr::io ftmr::scenario ftmr_warnings)
endif()
if(TARGET ftmr-merge)
  target_compile_definitions(ftmr-merge PRIVATE FTMR_DATA_DIR="${FTMR_DATA_DIR}")
endif()
