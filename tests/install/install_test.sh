#!/usr/bin/env bash
# install_test.sh BUILD_DIR SOURCE_DIR CXX: installs BUILD_DIR into a temporary prefix, compiles every
# installed header alone against it (a header that needs another one it does not include, or a
# header of the project that is not installed, fails here), then builds examples/ as a separate
# project with find_package(voxstore) and runs the examples.
set -euo pipefail
build=$1 source=$2 cxx=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

cmake --install "$build" --prefix "$prefix" >/dev/null

headers=("$prefix"/include/voxstore/*.h)
for header in "${headers[@]}"; do
  echo "#include <voxstore/${header##*/}>" >"$tmp/tu.cc"
  "$cxx" -std=c++20 -fsyntax-only -I "$prefix/include" "$tmp/tu.cc" || { echo "FAIL: ${header##*/} does not compile alone"; exit 1; }
done
echo "${#headers[@]} installed headers compile alone"

cmake -S "$source/examples" -B "$tmp/examples" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/examples" >/dev/null
"$tmp/examples/ingest_and_query" "$tmp/store"
"$tmp/examples/store_info" "$tmp/store"
"$tmp/examples/render_image" "$tmp/store" 0 128 "$tmp/sphere"
