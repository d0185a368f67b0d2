# ftmr_add_test(NAME <exe> SOURCES <files...> LIBS <targets...>)
# One Catch2 v2 executable per module; ctest discovers each TEST_CASE.
function(ftmr_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Catch2::Catch2WithMain ftmr_warnings)
  target_compile_definitions(${T_NAME} PRIVATE
    FTMR_DATA_DIR="${FTMR_DATA_DIR}"
    FTMR_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  catch_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}:" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

foreach(mod core sim planner control analysis optim pathplan scenario apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
