#!/usr/bin/env bash
# The README's demo command: installs what is missing, builds the voxstore binary, and runs
# `voxstore demo`. Arguments go to `voxstore demo` (e.g. --dir DIR to keep what it writes).
# It builds only the binary and leaves the build's options as they are, so scripts/test.sh can run
# before or after it on the same BUILD_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
TARGETS=voxstore bash scripts/build.sh
"${BUILD_DIR:-build}/tools/voxstore" demo "$@"
