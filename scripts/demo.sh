#!/usr/bin/env bash
# The README's demo command: installs what is missing, builds, and runs `voxstore demo`.
# Arguments go to `voxstore demo` (e.g. --dir DIR to keep what it writes).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh -DVOXSTORE_BUILD_TESTS=OFF -DVOXSTORE_BUILD_BENCHMARKS=OFF
"${BUILD_DIR:-build}/tools/voxstore" demo "$@"
