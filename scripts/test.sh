#!/usr/bin/env bash
# Command 2 of the README: set up (install packages, build with warnings as errors) and run
# every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh -DFTMR_WERROR=ON
ctest --test-dir "${FTMR_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
