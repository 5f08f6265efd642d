#!/usr/bin/env bash
# store_table41.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]: Table 4.1 (standard vs compact interval tree
# sizes) for every dataset in DATA_DIR and for synthetic RMI volumes (results in RESULTS.md,
# "## store (Table 4.1, ingest)").
#
# BUILD_DIR holds a Release build of the voxstore target; DATA_DIR is the shared data folder (one
# sub-folder per dataset, inputs *.raw.zst named name_NXxNYxNZ_type[...].raw.zst; a folder with
# several inputs is a time series, ingested as steps 0, 1, ... of one store). Stores go to a fresh
# directory under SCRATCH_PARENT (default $TMPDIR or /tmp), deleted on exit. Every store is ingested
# with the default options.
#   1. every dataset: one row per time step from `voxstore info --json`;
#   2. `synth --kind rmi` 2048x2048x1920 uint8, step 250 of 270 (the dissertation's §4.7.3 step),
#      or 1024^3 when the scratch file system lacks room (the row says which);
#   3. a 270-step store of 256^3 rmi (steps 0..269): catalog + all indexes, vs 3.2 MB in §4.7.3.
# Sizes are exact (no timing), so the figures do not depend on machine load.
set -euo pipefail

build=${1:?usage: store_table41.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]}
data=${2:?usage: store_table41.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]}
scratch=$(mktemp -d "${3:-${TMPDIR:-/tmp}}/voxstore-table41.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore
# shellcheck source=bench/shared_datasets.sh
source "$(dirname "$0")/shared_datasets.sh"

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u +%F)"
echo "voxstore: $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo
echo "| dataset | dims | type | t | grid metacells | N stored | distinct intervals | n endpoints | standard B | compact B | std/compact | data B | record B | volume B |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"

# Prints one table row per time step of store $2 (label $1).
rows() {
  "$voxstore" info --store "$2" --json | jq -r --arg name "$1" '
    . as $s | ($s.metacell_size) as $m
    | ([$s.dims[] | ((. - 2) / $m | floor) + 1] | .[0] * .[1] * .[2]) as $grid
    | ($s.dims[0] * $s.dims[1] * $s.dims[2]
       * ({"uint8": 1, "uint16": 2, "int16": 2, "float32": 4}[$s.type])) as $volume
    | $s.timesteps[]
    | "| \($name) | \($s.dims | map(tostring) | join("×")) | \($s.type) | \(.timestep) | \($grid) | \(.metacells) | \(.distinct_intervals) | \(.distinct_endpoints) | \(.standard_index_bytes) | \(.index_bytes) | \(if .index_bytes > 0 then (.standard_index_bytes / .index_bytes * 10 | round / 10) else "-" end) | \(.data_bytes) | \(.raw_bytes) | \($volume) |"'
}

for_each_shared_dataset rows

# 2. The largest rmi step the scratch file system can hold (raw + store, with a margin).
big_dims=2048,2048,1920
big_bytes=$((2048 * 2048 * 1920))
avail=$(df -B1 --output=avail "$scratch" | tail -1)
if ((avail < big_bytes * 2)); then
  big_dims=1024,1024,1024
fi
"$voxstore" synth --kind rmi --dims "$big_dims" --timestep 250 --out "$scratch/rmi.raw" >/dev/null
/usr/bin/time -v "$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/rmi" --json \
  >"$scratch/ingest.json" 2>"$scratch/time.txt"
rows "rmi t=250/270" "$scratch/rmi"
rm -f "$scratch"/rmi.raw "$scratch"/rmi.nhdr
big_ingest=$(jq -r '"\(.input_bytes) B in \(.seconds * 10 | round / 10) s = \(.input_mb_per_s | round) MB/s, external=\(.external)"' "$scratch/ingest.json")
big_rss=$(awk -F': ' '/Maximum resident set size/ { printf "%.0f", $2 / 1024 }' "$scratch/time.txt")
big_info=$("$voxstore" info --store "$scratch/rmi" --json | jq -r '"catalog \(.catalog_bytes) B + indexes \(.all_index_bytes) B"')
rm -rf "${scratch:?}/rmi"

# 3. A 270-step series of 256^3 rmi: every step its own synth + ingest (raw deleted after each).
for ((t = 0; t < 270; ++t)); do
  "$voxstore" synth --kind rmi --dims 256,256,256 --timestep "$t" --out "$scratch/step.raw" >/dev/null
  "$voxstore" ingest --input "$scratch/step.nhdr" --store "$scratch/series" --timestep "$t" >/dev/null
done
rm -f "$scratch"/step.raw "$scratch"/step.nhdr
echo
echo "rmi $big_dims uint8 t=250 ingest (default --memory-budget 2G): $big_ingest, peak RSS $big_rss MiB; $big_info"
"$voxstore" info --store "$scratch/series" --json | jq -r '
  "rmi 256^3 uint8, \(.timesteps | length) steps (0..269): catalog \(.catalog_bytes) B + indexes \(.all_index_bytes) B = \((.catalog_bytes + .all_index_bytes) / 1e6 * 1000 | round / 1000) MB; per step compact \([.timesteps[].index_bytes] | min)..\([.timesteps[].index_bytes] | max) B, standard \([.timesteps[].standard_index_bytes] | min)..\([.timesteps[].standard_index_bytes] | max) B (sum \([.timesteps[].standard_index_bytes] | add) B); n \([.timesteps[].distinct_endpoints] | min)..\([.timesteps[].distinct_endpoints] | max); data \([.timesteps[].data_bytes] | add) B"'
