#!/usr/bin/env bash
# balance_tables.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]: Tables 4.2/4.3 (load balance of the
# span-space striping, §4.4.2) for every dataset in DATA_DIR and for a synthetic RMI step (results
# in RESULTS.md, "## cluster (Tables 4.2, 4.3)").
#
# BUILD_DIR holds a build of the voxstore target; DATA_DIR is the shared data folder (one sub-folder
# per dataset of *.raw.zst inputs; a folder with several inputs is a time series, ingested as steps
# 0, 1, ... of one store). Stores go to a fresh directory under SCRATCH_PARENT (default $TMPDIR or
# /tmp), deleted on exit. `voxstore bench balance` stripes each step's
# stored metacells over p = 2, 4, 8, 16 partitions in memory and counts the active metacells per
# partition for 11 isovalues across the step's range (ctbunny: across its data range). Printed:
#   1. per dataset and step, p = 16: N, the bound 2*sqrt(N/p), and "isovalue:max-min" per isovalue;
#   2. Table 4.2's layout (isovalue, average N*/p, max difference) for the RMI step and two CT sets.
# Counts are exact (no timing), so the figures do not depend on machine load.
set -euo pipefail

build=${1:?usage: balance_tables.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]}
data=${2:?usage: balance_tables.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]}
scratch=$(mktemp -d "${3:-${TMPDIR:-/tmp}}/voxstore-balance.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore
# shellcheck source=bench/shared_datasets.sh
source "$(dirname "$0")/shared_datasets.sh"
detailed=(rmi ctbunny vhf_head_ct)
# Isovalue sweeps where the default (11 across the stored range) would mostly probe padding:
# ctbunny's field of view is padded with 63536, its data is 0..4095 (its README).
declare -A sweeps=([ctbunny]=186:4095:372)

echo "machine: $(nproc) cores; $(date -u +%F); voxstore $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo
echo "| dataset | type | t | N metacells | 2√(N/p) | isovalue:max−min, p = 16 | worst | ok |"
echo "|---|---|---|---|---|---|---|---|"

# Summary rows (p = 16) of the JSON lines in $2 (label $1, type $3).
summary() {
  jq -rs --arg name "$1" --arg type "$3" '
    map(select(.partitions == 16)) | group_by(.timestep)[]
    | "| \($name) | \($type) | \(.[0].timestep) | \(.[0].metacells) | \(.[0].bound * 10 | round / 10) | "
      + (map("\(.iso):\(.max_minus_min)") | join(", "))
      + " | \(map(.max_minus_min) | max) | \(if all(.ok) then "yes" else "NO" end) |"' "$2"
}

# Table 4.2's layout for the JSON lines in $2 (label $1), p = 16, step 0.
detail() {
  echo
  echo "$1, p = 16: N = $(jq -rs 'map(select(.partitions == 16 and .timestep == 0))[0].metacells' "$2"),"\
       "2√(N/p) = $(jq -rs 'map(select(.partitions == 16 and .timestep == 0))[0].bound * 10 | round / 10' "$2")"
  echo
  echo "| isovalue | N* | ave N*/p | max | min | max diff |"
  echo "|---|---|---|---|---|---|"
  jq -r 'select(.partitions == 16 and .timestep == 0)
    | "| \(.iso) | \(.active) | \(.average * 10 | round / 10) | \(.max_active) | \(.min_active) | \(.max_minus_min) |"' "$2"
}

measure() {  # name store
  "$voxstore" bench balance --store "$2" --json ${sweeps[$1]:+--iso "${sweeps[$1]}"} > "$scratch/$1.json"
  summary "$1" "$scratch/$1.json" "$("$voxstore" info --store "$2" --json | jq -r .type)"
}

for_each_shared_dataset measure

# RMI: step 250 of 270 (the dissertation's §4.7.3 step) at 512x512x480, a quarter of its resolution per axis.
"$voxstore" synth --kind rmi --dims 512,512,480 --timestep 250 --out "$scratch/rmi.raw" >/dev/null
"$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/rmi" >/dev/null
rm -f "$scratch/rmi.raw"
measure rmi "$scratch/rmi"

for name in "${detailed[@]}"; do
  [[ -f "$scratch/$name.json" ]] && detail "$name" "$scratch/$name.json"
done
