cmake_minimum_required(VERSION 3.20)
project(ftmr VERSION 0.1.0 LANGUAGES CXX)

# ftmr: design and verification of fault-tolerant multirotors.
# One static library per module, ftmr_<module> (alias ftmr::<module>), from include/ftmr/<module>
# and src/<module> (ftmr_add_module, cmake/FtmrModule.cmake). A module sees only the headers of
# the modules it links, so the compiler enforces this graph (tests/boundaries checks it):
#   ftmr_core      Eigen (+ toml++ private): conventions, State, 2-D geometry, airframe, loader
#   ftmr_sim       core: dynamics, simulator, recorder
#   ftmr_planner   sim: fault model, periodic equilibrium, ASMP/PSMP, real-time planner
#   ftmr_control   planner: NDI FTC, closed-loop runner
#   ftmr_analysis  core (+ CGAL, NLopt private): fault-tolerance analysis of any airframe
#   ftmr_optim     planner (+ NLopt, Ipopt private): offline phi_PE / PSMP-amplitude optimisation
#   ftmr_baselines planner (+ NLopt private): the reference-governor baseline
#   ftmr_pathplan  core (+ OMPL private): RRT* routes around obstacles
#   ftmr_scenario  control, baselines, pathplan (+ nlohmann_json, threads private): the scenarios

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FTMR_WERROR "Treat warnings as errors" OFF)
option(FTMR_BUILD_TESTS "Build Catch2 tests" ON)
option(FTMR_TEST_PCH "Precompile Catch2 and Eigen once per test executable" ON)
option(FTMR_BUILD_BENCHMARKS "Build Google Benchmark executables" ON)
# FTMR_PYTHON: the Python module `ftmr` (pybind11, python/), built into <build>/python/ftmr and
# tested by pytest through ctest (docs/python.md). The module libraries are then compiled as
# position-independent code (they are linked into a shared object).
option(FTMR_PYTHON "Build the Python module ftmr (pybind11) into <build>/python and its pytest suite" OFF)
option(FTMR_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer (any report aborts)" OFF)
# FTMR_FUZZ (clang + FTMR_SANITIZE): the modules holding the parsers the fuzzers exercise
# (FTMR_FUZZ_MODULES) also get libFuzzer's coverage instrumentation, and the libFuzzer targets of
# tests/fuzz are built in the same tree, linked against the module libraries (scripts/fuzz.sh;
# the test suite of that tree runs as usual). The numerical modules stay uninstrumented for
# coverage: comparison tracing in their hot loops made the suite many times slower.
option(FTMR_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang and FTMR_SANITIZE)" OFF)
if(FTMR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FTMR_FUZZ)
  if(NOT FTMR_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FTMR_FUZZ needs -DFTMR_SANITIZE=ON and clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(FTMR_FUZZ_MODULES core io import scenario)
endif()

enable_testing()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(CGAL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED)  # SVG/XML validity checks in tests (and the SDF importer)

# Warnings for our own targets (PRIVATE).
add_library(ftmr_warnings INTERFACE)
target_compile_options(ftmr_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${FTMR_WERROR}>:-Werror>)

# Where the shipped data lives (tests and apps locate presets through this).
set(FTMR_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

if(FTMR_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FtmrModule)

add_subdirectory(src)
add_subdirectory(apps)
if(FTMR_PYTHON)
  add_subdirectory(python)
endif()
if(FTMR_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()
if(FTMR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FTMR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
