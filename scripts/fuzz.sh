#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang) and runs each for a bounded time, seeded
# with the shipped data (tests/fuzz/corpus/<target>/). A crash input is copied into
# tests/fuzz/regressions/<target>/ (replayed by every ordinary test run) and the script fails.
#   scripts/fuzz.sh [SECONDS_PER_TARGET]      (default 30; e.g. 3600 for a long run)
# Longer runs: FUZZ_JOBS=2 scripts/fuzz.sh 3600 runs two fuzzing processes per target.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-30}
JOBS=${FUZZ_JOBS:-1}
source scripts/sanitizer-flags.sh
FTMR_EXTRA_PACKAGES="$SAN_PACKAGES" scripts/setup.sh --packages-only
# The fuzz targets live in the sanitizer tree (clang, ASan + UBSan + libFuzzer coverage), the same
# tree scripts/test.sh runs the test suite in: configured identically, nothing is built twice.
B=$(realpath -m "$SAN_BUILD_DIR")
cmake -S . -B "$B" -G Ninja "${SAN_CMAKE_ARGS[@]}" >&2
cmake --build "$B" -j "$(nproc)" --target fuzz_airframe fuzz_rotor_list fuzz_px4 fuzz_sdf fuzz_scenario >&2
B=$B/tests/fuzz
status=0
for target in airframe rotor_list px4 sdf scenario; do
  work=$(mktemp -d)
  cp tests/fuzz/corpus/$target/* "$work/" 2>/dev/null || true
  echo "fuzz: $target for ${SECONDS_PER_TARGET} s" >&2
  set +e
  (cd "$work" && "$B/fuzz_$target" -max_total_time="$SECONDS_PER_TARGET" -max_len=8192 -jobs="$JOBS" \
      -workers="$JOBS" -print_final_stats=1 "$work" > "$work/log.txt" 2>&1)
  rc=$?
  set -e
  grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$work"/log.txt "$work"/fuzz-*.log 2>/dev/null | sed "s#^#fuzz: $target: #" >&2 || true
  for c in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
    [ -e "$c" ] || continue
    cp "$c" tests/fuzz/regressions/$target/
    echo "fuzz: $target: FOUND $(basename "$c") -> tests/fuzz/regressions/$target/" >&2
    status=1
  done
  if [ $rc -ne 0 ] && [ $status -eq 0 ]; then tail -20 "$work/log.txt" >&2; status=1; fi
  rm -rf "$work"
done
exit $status
