# libFuzzer targets (clang only): configured as their own small project by scripts/fuzz.sh,
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
# They compile the few library sources they exercise with -fsanitize=fuzzer,address,undefined.
# The seed corpora live in corpus/<target>/, crash inputs found are kept in regressions/<target>/
# and replayed by tests/core/fuzz_regression_test.cpp in every ordinary test run.
cmake_minimum_required(VERSION 3.20)
project(ftmr_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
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

foreach(t fuzz_airframe fuzz_rotor_list)
  target_compile_options(${t} PRIVATE ${FLAGS})
  target_link_options(${t} PRIVATE ${FLAGS})
endforeach()
