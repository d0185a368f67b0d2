# verify-envelope: recovery envelopes (scenario/envelope.hpp); end-to-end tests in
# tests/apps/verify_envelope_test.cpp.
if(TARGET ftmr::scenario)
  add_executable(verify-envelope ${CMAKE_CURRENT_SOURCE_DIR}/verify-envelope.cpp)
  target_link_libraries(verify-envelope PRIVATE ftmr::io ftmr::scenario ftmr_warnings)
endif()
