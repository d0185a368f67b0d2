cmake_minimum_required(VERSION 3.20)
project(ftmr VERSION 0.1.0 LANGUAGES CXX)

# ftmr: design and verification of fault-tolerant multirotors.
# Targets are split only where a third-party dependency enters:
#   ftmr_core     Eigen (+ toml++ privately). Folders core/ (airframe model, loader, effectiveness),
#                 sim/ (simulator), planner/ (PE, ASMP/PSMP), control/ (NDI FTC); aliases
#                 ftmr::sim, ftmr::planner, ftmr::control name the same target.
#   ftmr_analysis core + CGAL/NLopt (private): fault-tolerance analysis of any airframe
#   ftmr_optim    core + NLopt/Ipopt (private): offline optimisation (phi_PE, PSMP amplitude)
#   ftmr_scenario core + nlohmann_json/threads (private): the paper's simulation scenarios

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FTMR_WERROR "Treat warnings as errors" OFF)
option(FTMR_BUILD_TESTS "Build Catch2 tests" ON)
option(FTMR_BUILD_BENCHMARKS "Build Google Benchmark executables" ON)
option(FTMR_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer (any report aborts)" OFF)
if(FTMR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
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

add_subdirectory(src)
add_subdirectory(apps)
if(FTMR_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()
if(FTMR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
