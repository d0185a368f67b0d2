#!/usr/bin/env bash
# Command 2 of the README (and of CI, .ci/run): installs what is missing, builds the whole project
# (libraries, CLIs, tests, benchmarks) with clang, AddressSanitizer + UndefinedBehaviorSanitizer and
# warnings as errors into build-san/, runs every test through ctest there (any sanitizer report,
# leaks included, fails its test), then runs the libFuzzer targets built in the same tree for a
# bounded time (a crash input becomes a regression file replayed by ctest). The pytest suite of the
# Python module (python/tests) is one of those ctest tests (python_pytest, docs/python.md).
# The sanitizer tree is the one test tree of CI: a second (release) tree doubled the build time
# and did not fit the 40-minute budget of the 2-core CI machine (docs/commands.md).
#   FTMR_RELEASE_TESTS=1  first build the release tree (gcc, -Werror, build/) and run ctest there
#   FTMR_SANITIZERS=0     skip the sanitizer tree (then the release tree is tested instead)
#   FTMR_FUZZ_SECONDS=N   seconds per fuzz target (default 20; 0 skips fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."
J=$(nproc)
t0=$SECONDS
source scripts/sanitizer-flags.sh
unset FTMR_BUILD_TARGET  # command 2 builds every target (command 1 builds only ftmr_apps)

if [ "${FTMR_RELEASE_TESTS:-0}" = 1 ] || [ "${FTMR_SANITIZERS:-1}" = 0 ]; then
  echo "== test: release build (gcc, build/), warnings as errors" >&2
  FTMR_EXTRA_PACKAGES="chromium $PY_PACKAGES" scripts/setup.sh -DFTMR_WERROR=ON -DFTMR_PYTHON=ON
  ctest --test-dir "${FTMR_BUILD_DIR:-build}" --output-on-failure -j "$J"
  echo "== release tests done after $((SECONDS - t0)) s" >&2
fi

if [ "${FTMR_SANITIZERS:-1}" != 0 ]; then
  echo "== test: the whole suite under ASan + UBSan (clang, -Werror, $SAN_BUILD_DIR/)" >&2
  FTMR_EXTRA_PACKAGES="$SAN_PACKAGES" FTMR_BUILD_DIR="$SAN_BUILD_DIR" scripts/setup.sh "${SAN_CMAKE_ARGS[@]}"
  echo "== sanitizer tree built after $((SECONDS - t0)) s" >&2
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$SAN_BUILD_DIR" --output-on-failure -j "$J" --timeout 900
  echo "== sanitizer tests done after $((SECONDS - t0)) s" >&2
fi

FUZZ=${FTMR_FUZZ_SECONDS:-20}
if [ "$FUZZ" != 0 ]; then
  echo "== test: libFuzzer targets, ${FUZZ} s each (scripts/fuzz.sh)" >&2
  scripts/fuzz.sh "$FUZZ"
fi
echo "== all tests passed after $((SECONDS - t0)) s" >&2
