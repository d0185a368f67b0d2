# Sourced (not run) by scripts/test.sh and scripts/fuzz.sh: the CMake arguments of the sanitizer
# tree (build-san/), which holds the test suite under ASan + UBSan and the libFuzzer targets:
# clang, -O1 with line tables, warnings as errors, every TU with ASan + UBSan, libFuzzer
# coverage instrumentation for the parser modules; benchmarks compiled (not run: timings under
# sanitizers mean nothing).
SAN_CMAKE_ARGS=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
  -DFTMR_WERROR=ON -DFTMR_SANITIZE=ON -DFTMR_FUZZ=ON -DFTMR_BUILD_BENCHMARKS=ON)
SAN_PACKAGES="clang libclang-rt-14-dev chromium"
SAN_BUILD_DIR=${FTMR_SAN_BUILD_DIR:-build-san}
