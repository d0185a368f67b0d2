# Sourced (not run) by scripts/test.sh and scripts/fuzz.sh: the CMake arguments of the sanitizer
# tree (build-san/), which holds the test suite under ASan + UBSan and the libFuzzer targets:
# clang, -O1 with line tables, warnings as errors, every TU with ASan + UBSan, libFuzzer
# coverage instrumentation for the parser modules; benchmarks compiled (not run: timings under
# sanitizers mean nothing); the Python module ftmr (pybind11) and its pytest suite, run by ctest
# with the ASan runtime preloaded into Debian's /usr/bin/python3 (docs/python.md).
SAN_CMAKE_ARGS=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
  -DFTMR_WERROR=ON -DFTMR_SANITIZE=ON -DFTMR_FUZZ=ON -DFTMR_BUILD_BENCHMARKS=ON -DFTMR_PYTHON=ON)
# The Python module's packages (Debian's, for /usr/bin/python3): headers, numpy, pytest, matplotlib.
PY_PACKAGES="pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-matplotlib"
SAN_PACKAGES="clang libclang-rt-14-dev chromium $PY_PACKAGES"
SAN_BUILD_DIR=${FTMR_SAN_BUILD_DIR:-build-san}
