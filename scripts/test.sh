#!/usr/bin/env bash
# Command 2 of the README: set up (install packages, build with warnings as errors) and run
# every test through ctest; then the same suite built with AddressSanitizer +
# UndefinedBehaviorSanitizer (any report fails the run); then the libFuzzer targets for a bounded
# time, whose crash inputs become regression files replayed by ctest.
#   FTMR_SANITIZERS=1  also run step 2 (off by default until the ASan suite has been timed on the
#                      2-core CI machine)      FTMR_FUZZ_SECONDS=N  seconds per fuzz target (default 20; 0 skips)
set -euo pipefail
cd "$(dirname "$0")/.."
J=$(nproc)

echo "== test 1/3: release build, warnings as errors" >&2
scripts/setup.sh -DFTMR_WERROR=ON
ctest --test-dir "${FTMR_BUILD_DIR:-build}" --output-on-failure -j "$J"

if [ "${FTMR_SANITIZERS:-0}" = 1 ]; then
  echo "== test 2/3: the whole suite under ASan + UBSan (build-asan/)" >&2
  FTMR_BUILD_DIR=build-asan scripts/setup.sh -DFTMR_WERROR=ON -DFTMR_SANITIZE=ON -DFTMR_BUILD_BENCHMARKS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$J" --timeout 900
fi

FUZZ=${FTMR_FUZZ_SECONDS:-20}
if [ "$FUZZ" != 0 ]; then
  echo "== test 3/3: libFuzzer targets, ${FUZZ} s each (scripts/fuzz.sh)" >&2
  scripts/fuzz.sh "$FUZZ"
fi
echo "== all tests passed" >&2
