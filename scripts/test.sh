#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
extra=()
[ "${CI:-}" = "true" ] && extra+=(-DVOXSTORE_WARNINGS_AS_ERRORS=ON)
bash scripts/build.sh "${extra[@]}" "$@"
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 600
