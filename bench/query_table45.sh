#!/usr/bin/env bash
# query_table45.sh BUILD_DIR [SCRATCH_PARENT] [SIZE] [REPEATS]: Table 4.5 (one isovalue over 16 time
# steps) on an rmi series (results in RESULTS.md, "## query (Tables 4.4, 4.5, goals)").
#
# BUILD_DIR holds a Release build of the voxstore target. Files go to a fresh directory under
# SCRATCH_PARENT (default $TMPDIR or /tmp), deleted on exit. Steps 180..195 of 270 of SIZE^3 uint8
# rmi (SIZE default 1024) are written by `voxstore synth` one at a time and ingested as steps
# 180..195 of one store (each raw file deleted after its ingest). Then
# `query --timestep 180:195 --iso 70 --count-only --io direct` (cold cache) runs REPEATS times
# (default 3), each its own process; medians per step.
set -euo pipefail

build=${1:?usage: query_table45.sh BUILD_DIR [SCRATCH_PARENT] [SIZE] [REPEATS]}
scratch=$(mktemp -d "${2:-${TMPDIR:-/tmp}}/voxstore-table45.XXXXXX")
size=${3:-1024}
repeats=${4:-3}
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u +%F)"
echo "voxstore: $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown)"
for ((t = 180; t <= 195; ++t)); do
  "$voxstore" synth --kind rmi --dims "$size,$size,$size" --timestep "$t" --out "$scratch/step.raw" >/dev/null
  "$voxstore" ingest --input "$scratch/step.nhdr" --store "$scratch/series" --timestep "$t" >/dev/null
done
rm -f "$scratch/step.raw" "$scratch/step.nhdr"
"$voxstore" info --store "$scratch/series" --json | jq -r '"store: rmi \(.dims | map(tostring) | join("x")) \(.type), steps \(.timesteps[0].timestep)..\(.timesteps[-1].timestep) of 270, data \([.timesteps[].data_bytes] | add) B, catalog \(.catalog_bytes) B + indexes \(.all_index_bytes) B"'

for ((r = 0; r < repeats; ++r)); do
  "$voxstore" query --store "$scratch/series" --timestep 180:195 --iso 70 --count-only --io direct --json \
    >>"$scratch/runs.json"
done
echo
echo "Table 4.5: --timestep 180:195 --iso 70 --count-only --io direct (cold), medians of $repeats runs"
echo
echo "| time step | active MC | triangles | retrieval s | triangulation s | total s | Mtri/s |"
echo "|---|---|---|---|---|---|---|"
jq -r '[.timestep, .active_metacells, .triangles, .seconds.retrieval, .seconds.triangulation, .seconds.total] | @tsv' \
  "$scratch/runs.json" >"$scratch/runs.tsv"
for ((t = 180; t <= 195; ++t)); do
  awk -F'\t' -v t="$t" '$1 == t' "$scratch/runs.tsv" >"$scratch/one.tsv"
  col() { cut -f"$1" "$scratch/one.tsv" | median; }
  awk -v t="$t" -v a="$(col 2)" -v n="$(col 3)" -v r="$(col 4)" -v g="$(col 5)" -v s="$(col 6)" \
    'BEGIN { printf "| %d | %d | %d | %.2f | %.2f | %.2f | %.2f |\n", t, a, n, r, g, s, n / s / 1e6 }'
done
