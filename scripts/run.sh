#!/usr/bin/env bash
# Command 1 of the README: set up (install packages, build) and run the main job on the shipped
# presets. Writes the reports into ./out (each file written atomically) and prints a summary.
# Builds only the CLIs and the libraries they link (target ftmr_apps) in the release tree build/:
# no tests, no benchmarks (those are command 2's, scripts/test.sh). The tree stays configured as
# usual, so building the rest there later (e.g. FTMR_RELEASE_TESTS=1 scripts/test.sh, or
# `cmake --build build --target bm_planner`) reuses what this script compiled.
set -euo pipefail
cd "$(dirname "$0")/.."
FTMR_BUILD_TARGET=ftmr_apps scripts/setup.sh
B=${FTMR_BUILD_DIR:-build}
OUT=${FTMR_OUT_DIR:-out}
mkdir -p "$OUT"

echo "== ftmr-report: effectiveness matrices and single-rotor-failure table (with hover verdicts) of every preset -> $OUT/report.json" >&2
"$B/apps/ftmr-report" --airframes data/airframes --out "$OUT/report.json"

if [ -x "$B/apps/hover-after-failure" ]; then
  echo "== hover-after-failure: hexacopter paper, every single failure and pair -> $OUT/hover.json" >&2
  "$B/apps/hover-after-failure" --airframe data/airframes/hexacopter_paper.toml --max-failures 2 --out "$OUT"
  echo "== hover-after-failure: every preset (hexacopters with pairs) -> $OUT/hover/<preset>.json" >&2
  mkdir -p "$OUT/hover"
  for f in data/airframes/*.toml; do
    name=$(basename "$f" .toml)
    k=1
    [ "$(grep -c '^\[\[rotors\]\]' "$f")" -ge 6 ] && k=2
    "$B/apps/hover-after-failure" --airframe "$f" --max-failures "$k" --json > "$OUT/hover/$name.json.tmp" \
      && mv "$OUT/hover/$name.json.tmp" "$OUT/hover/$name.json"
  done
fi

if [ -x "$B/apps/design-tilt-angle" ]; then
  echo "== design-tilt-angle: hexacopter paper (Giribet et al. Example 2, q_max = 0.01 N m) -> $OUT/tilt/" >&2
  "$B/apps/design-tilt-angle" --airframe data/airframes/hexacopter_paper.toml --qmax 0.01 \
    --out "$OUT/tilt" --plot --json > "$OUT/tilt.json.tmp" && mv "$OUT/tilt.json.tmp" "$OUT/tilt.json"
fi
if [ -x "$B/apps/optimise-phiPE" ]; then
  echo "== optimise-phiPE: quadrotor paper (Nam et al. Table 1, rotor 4 lost) -> $OUT/phipe/" >&2
  "$B/apps/optimise-phiPE" --airframe data/airframes/quadrotor_paper.toml --failed-rotor 4 \
    --out "$OUT/phipe" --plot --json > "$OUT/phipe.json.tmp" && mv "$OUT/phipe.json.tmp" "$OUT/phipe.json"
fi
if [ -x "$B/apps/simulate-scenario" ]; then
  echo "== simulate-scenario II: waypoint flight after losing rotor 4, stand-alone FTC vs planner -> $OUT/scenario_II.json" >&2
  "$B/apps/simulate-scenario" --scenario II --controller all --json > "$OUT/scenario_II.json.tmp" \
    && mv "$OUT/scenario_II.json.tmp" "$OUT/scenario_II.json"
  "$B/apps/simulate-scenario" --scenario II --controller all 2>/dev/null
fi
if [ -x "$B/apps/verify-envelope" ]; then
  echo "== verify-envelope: quadrotor paper, rotor 4 lost, phi0/theta0 in [-40, 40] deg step 5, PD/SMC/BSC, the paper's set-up (--setup paper) -> $OUT/envelope.json, $OUT/envelope/" >&2
  "$B/apps/verify-envelope" --airframe data/airframes/quadrotor_paper.toml --failed-rotor 4 --setup paper --phi0-range -40 40 \
    --theta0-range -40 40 --step 5 --controller all --out "$OUT/envelope" --json > "$OUT/envelope.json.tmp" \
    && mv "$OUT/envelope.json.tmp" "$OUT/envelope.json"
fi
if [ -x "$B/apps/ftmr-html-report" ]; then
  echo "== ftmr-html-report: one self-contained page of everything above -> $OUT/report.html" >&2
  "$B/apps/ftmr-html-report" --in "$OUT" --out "$OUT/report.html"
fi
echo "== done: results in $OUT/ (open $OUT/report.html)" >&2
ls -1 "$OUT" >&2
