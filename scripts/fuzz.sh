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
cmake --build "$B" -j "$(nproc)" --target fuzz_airframe fuzz_rotor_list fuzz_px4 fuzz_sdf fuzz_scenario fuzz_scenario_cli fuzz_shard >&2
B=$B/tests/fuzz
# One target per core at a time (CI's time budget: 7 targets x 20 s in 80 s on 2 cores); each
# target's summary and findings are printed when it ends.
PAR=${FUZZ_PARALLEL:-$(nproc)}
fuzz_one() {
  local target=$1 work rc status=0
  work=$(mktemp -d)
  cp tests/fuzz/corpus/$target/* "$work/" 2>/dev/null || true
  set +e
  (cd "$work" && "$B/fuzz_$target" -max_total_time="$SECONDS_PER_TARGET" -max_len=8192 -jobs="$JOBS" \
      -workers="$JOBS" -print_final_stats=1 "$work" > "$work/log.txt" 2>&1)
  rc=$?
  set -e
  {
    echo "fuzz: $target for ${SECONDS_PER_TARGET} s"
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$work"/log.txt "$work"/fuzz-*.log 2>/dev/null | sed "s#^#fuzz: $target: #" || true
    for c in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
      [ -e "$c" ] || continue
      cp "$c" tests/fuzz/regressions/$target/
      echo "fuzz: $target: FOUND $(basename "$c") -> tests/fuzz/regressions/$target/"
      status=1
    done
    if [ $rc -ne 0 ] && [ $status -eq 0 ]; then tail -20 "$work/log.txt"; status=1; fi
  } >&2
  rm -rf "$work"
  echo "$status" > "$STATUS_DIR/$target"
}
STATUS_DIR=$(mktemp -d)
trap 'rm -rf "$STATUS_DIR"' EXIT
TARGETS=(airframe rotor_list px4 sdf scenario scenario_cli shard)
for target in "${TARGETS[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$PAR" ]; do sleep 0.5; done
  fuzz_one "$target" &
done
wait
status=0
for target in "${TARGETS[@]}"; do
  # A target that left no status (killed) counts as failed.
  [ "$(cat "$STATUS_DIR/$target" 2>/dev/null)" = 0 ] || { echo "fuzz: $target failed" >&2; status=1; }
done
exit $status
