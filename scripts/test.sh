#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs the whole test suite.
# Extra arguments go to cmake. The tests are switched on whatever BUILD_DIR's cache says, and a
# run that finds no tests fails (ctest --no-tests=error). CTEST_ARGS adds ctest options, e.g.
# CTEST_ARGS="-L quick" or CTEST_ARGS="-R query".
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
extra=(-DVOXSTORE_BUILD_TESTS=ON)
[ "${CI:-}" = "true" ] && extra+=(-DVOXSTORE_WARNINGS_AS_ERRORS=ON)
bash scripts/build.sh "${extra[@]}" "$@"
# shellcheck disable=SC2086  # CTEST_ARGS is split into options on purpose
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure --no-tests=error -j "${JOBS:-$(nproc)}" --timeout 600 \
  ${CTEST_ARGS:-}
