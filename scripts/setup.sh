#!/usr/bin/env bash
# Installs the Debian packages ftmr needs (only the missing ones), then configures and builds
# with Ninja into ./build (or $FTMR_BUILD_DIR) and builds everything (or only $FTMR_BUILD_TARGET).
# Idempotent.
# Usage: scripts/setup.sh [extra cmake args...]
#        scripts/setup.sh --packages-only          (install only; no configure/build)
#   FTMR_EXTRA_PACKAGES="a b"  also install these Debian packages (the sanitizer tree: clang)
#   FTMR_BUILD_TARGET=T        build only target T and what it links (scripts/run.sh: ftmr_apps)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev coinor-libipopt-dev libnlopt-dev libnlopt-cxx-dev libcgal-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  catch2 libbenchmark-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libtbb-dev
  gnuplot-nox libtinyxml2-dev
  parallel
)
read -r -a extra <<< "${FTMR_EXTRA_PACKAGES:-}"
PACKAGES+=("${extra[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

[ "${1:-}" = --packages-only ] && exit 0
BUILD_DIR=${FTMR_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >&2
cmake --build "$BUILD_DIR" -j "$(nproc)" ${FTMR_BUILD_TARGET:+--target "$FTMR_BUILD_TARGET"} >&2
