#!/usr/bin/env bash
# Configures and builds voxstore into BUILD_DIR (default build/). Extra arguments go to cmake.
#   BUILD_DIR=build-asan scripts/build.sh -DVOXSTORE_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=Debug
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build_dir" "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs"
