#!/usr/bin/env bash
# Configures and builds voxstore into BUILD_DIR (default build/). Extra arguments go to cmake.
# TARGETS (space-separated) builds only those targets, e.g. TARGETS=voxstore; default: all.
#   BUILD_DIR=build-asan scripts/build.sh -DVOXSTORE_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=Debug
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
targets=()
for t in ${TARGETS:-}; do targets+=(--target "$t"); done
cmake -S . -B "$build_dir" "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs" "${targets[@]}"
