# ftmr_add_test(NAME <exe> SOURCES <files...> LIBS <targets...> [ALLOC_COUNTER] [RUN_PROCESS])
# One Catch2 v2 executable per module; ctest discovers each TEST_CASE. ALLOC_COUNTER links the
# heap-allocation counter of tests/support/alloc_counter.hpp (operator new + wrapped malloc).
# RUN_PROCESS links the shell-free process runner of tests/support/run_process.hpp. The header-only
# tests/support/fuzz_inputs.hpp (corpus / regression replay) needs nothing.
function(ftmr_add_test)
  cmake_parse_arguments(T "ALLOC_COUNTER;RUN_PROCESS" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  if(T_ALLOC_COUNTER)
    target_sources(${T_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support/alloc_counter.cpp)
    target_link_options(${T_NAME} PRIVATE -Wl,--wrap=malloc)
  endif()
  if(T_RUN_PROCESS)
    target_sources(${T_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support/run_process.cpp)
  endif()
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Catch2::Catch2WithMain ftmr_warnings)
  if(FTMR_TEST_PCH)
    # Catch2's single header and Eigen are parsed once per executable instead of once per TU
    # (clang -O1 + ASan: 6.6 s -> 3.7 s for tests/planner/planner_test.cpp; CI's time budget).
    # Eigen3::Eigen is linked for the PCH's sake (test_solvers' library has no Eigen of its own).
    target_link_libraries(${T_NAME} PRIVATE Eigen3::Eigen)
    target_precompile_headers(${T_NAME} PRIVATE <catch2/catch.hpp> <Eigen/Dense> <string> <vector>)
  endif()
  target_compile_definitions(${T_NAME} PRIVATE
    FTMR_DATA_DIR="${FTMR_DATA_DIR}"
    FTMR_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # --warn NoTests: a test whose filter matches no test case fails instead of passing with "No
  # tests ran" (a ';' in a TEST_CASE name splits it into ctest entries that match nothing).
  catch_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}:" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       EXTRA_ARGS --warn NoTests)
endfunction()

foreach(mod core solvers import sim planner control analysis optim equilibrium baselines pathplan scenario io apps boundaries)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
