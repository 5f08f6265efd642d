#!/usr/bin/env bash
# store_bytes.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT] [RMI_DIMS]: what one copy of the data costs on
# disk (results in RESULTS.md, "store bytes: one copy"). Every dataset of DATA_DIR (bench/shared_datasets.sh)
# and a synthetic rmi step (RMI_DIMS, default 1024,1024,1024; step 250 of 270) is ingested with
# --compress none and with zstd; one row each: raw volume bytes, bricks, index, metacell map (its BONO
# tree and its location / sub-block tables), every file of the store, and store ÷ bricks (the goal:
# at most 1.05). Stores go to a fresh directory under SCRATCH_PARENT (default $TMPDIR or /tmp),
# deleted on exit. Sizes are exact, so the figures do not depend on machine load.
set -euo pipefail

build=${1:?usage: store_bytes.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT] [RMI_DIMS]}
data=${2:?usage: store_bytes.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT] [RMI_DIMS]}
scratch=$(mktemp -d "${3:-${TMPDIR:-/tmp}}/voxstore-bytes.XXXXXX")
rmi_dims=${4:-1024,1024,1024}
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore
# shellcheck source=bench/shared_datasets.sh
source "$(dirname "$0")/shared_datasets.sh"

echo "machine: $(nproc) cores; $(date -u +%F); voxstore $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo
echo "| dataset | compress | steps | raw B | bricks B | index B | map BONO B | map tables B | store B | store ÷ bricks | store ÷ raw |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"

# One row for store $2 (label $1): sums over its steps; "store" is every file on disk but the catalog.
row() {
  "$voxstore" info --store "$2" --json | jq -r --arg name "$1" --arg compress "$compress" '
    . as $s
    | ($s.dims[0] * $s.dims[1] * $s.dims[2] * ({"uint8": 1, "uint16": 2, "int16": 2, "float32": 4}[$s.type])) as $raw
    | ([$s.timesteps[] | .files.bricks] | add) as $bricks
    | ([$s.timesteps[] | .step_bytes] | add) as $store
    | "| \($name) | \($compress) | \($s.timesteps | length) | \($raw * ($s.timesteps | length)) | \($bricks) | \([$s.timesteps[] | .files.index] | add) | \([$s.timesteps[] | .map_bono_bytes] | add) | \([$s.timesteps[] | .map_location_bytes] | add) | \($store) | \($store / $bricks * 1000 | round / 1000) | \($store / $raw / ($s.timesteps | length) * 100 | round / 100) |"'
}

"$voxstore" synth --kind rmi --dims "$rmi_dims" --timestep 250 --out "$scratch/rmi.raw" >/dev/null
for compress in none zstd; do
  ingest_flags=(--compress "$compress")
  for_each_shared_dataset row
  "$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/rmi" "${ingest_flags[@]}" >/dev/null
  row "rmi $rmi_dims" "$scratch/rmi"
  rm -rf "$scratch/rmi"
done
