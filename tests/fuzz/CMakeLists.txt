# libFuzzer targets (clang only): configured as their own small project by scripts/fuzz.sh,
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
# They compile the few library sources they exercise with -fsanitize=fuzzer,address,undefined.
# The seed corpora live in corpus/<target>/, crash inputs found are kept in regressions/<target>/
# and replayed in every ordinary test run by tests/core/fuzz_regression_test.cpp (airframe) and
# tests/import/fuzz_regression_test.cpp (px4, sdf).
cmake_minimum_required(VERSION 3.20)
project(ftmr_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyxml2 REQUIRED)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g -O1)

add_executable(fuzz_airframe fuzz_airframe.cpp
  ${ROOT}/src/core/airframe.cpp ${ROOT}/src/core/airframe_io.cpp ${ROOT}/src/core/effectiveness.cpp)
target_include_directories(fuzz_airframe PRIVATE ${ROOT}/include)
target_link_libraries(fuzz_airframe PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus)

add_executable(fuzz_rotor_list fuzz_rotor_list.cpp ${ROOT}/src/io/cli.cpp ${ROOT}/src/io/output.cpp ${ROOT}/src/io/interrupt.cpp
  ${ROOT}/src/core/airframe.cpp ${ROOT}/src/core/airframe_io.cpp ${ROOT}/src/core/effectiveness.cpp)
target_include_directories(fuzz_rotor_list PRIVATE ${ROOT}/include)
target_link_libraries(fuzz_rotor_list PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus CLI11::CLI11)

set(IMPORT_SOURCES ${ROOT}/src/import/import_error.cpp ${ROOT}/src/import/px4_params.cpp
  ${ROOT}/src/import/overlay.cpp ${ROOT}/src/import/sdf_model.cpp ${ROOT}/src/import/convert.cpp
  ${ROOT}/src/core/airframe.cpp ${ROOT}/src/core/airframe_io.cpp ${ROOT}/src/core/effectiveness.cpp)
foreach(t fuzz_px4 fuzz_sdf)
  add_executable(${t} ${t}.cpp ${IMPORT_SOURCES})
  target_include_directories(${t} PRIVATE ${ROOT}/include)
  target_link_libraries(${t} PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus tinyxml2::tinyxml2)
endforeach()

foreach(t fuzz_airframe fuzz_rotor_list fuzz_px4 fuzz_sdf)
  target_compile_options(${t} PRIVATE ${FLAGS})
  target_link_options(${t} PRIVATE ${FLAGS})
endforeach()
