#!/usr/bin/env bash
# store_ingest.sh BUILD_DIR [SCRATCH_PARENT] [REPEATS]: ingest throughput and peak RSS (results in
# RESULTS.md, "## store (Table 4.1, ingest)").
#
# BUILD_DIR holds a Release build of the voxstore target. Files go to a fresh directory under
# SCRATCH_PARENT (default $TMPDIR or /tmp), deleted on exit. The input is 1024^3 uint8 rmi (step 250
# of 270, 1 GiB) written once by `voxstore synth`; it stays in the page cache (warm input), so the
# figures are those of the ingest itself. Every run ingests into a fresh store. Configurations:
# default --memory-budget (2G: in memory) and 256M (external distribution sort), --compress none and
# zstd (what every ingest writes: bricks, index and metacell map). Each runs REPEATS
# times (default 3); the medians are printed: the tool's own seconds and input MB/s, wall seconds
# from /usr/bin/time -v, peak RSS.
set -euo pipefail

build=${1:?usage: store_ingest.sh BUILD_DIR [SCRATCH_PARENT] [REPEATS]}
scratch=$(mktemp -d "${2:-${TMPDIR:-/tmp}}/voxstore-ingest.XXXXXX")
repeats=${3:-3}
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u +%F)"
echo "voxstore: $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown)"
"$voxstore" synth --kind rmi --dims 1024,1024,1024 --timestep 250 --out "$scratch/rmi.raw" >/dev/null
cat "$scratch/rmi.raw" >/dev/null  # warm the page cache
echo
echo "| budget | compress | path | seconds (tool) | input MB/s (tool) | wall s | wall MB/s | peak RSS MiB | brick data B | step files B |"
echo "|---|---|---|---|---|---|---|---|---|---|"

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

# One configuration: budget compress.
run() {
  local budget=$1 compress=$2
  : >"$scratch/runs.txt"
  for ((r = 0; r < repeats; ++r)); do
    rm -rf "$scratch/store"
    /usr/bin/time -v "$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/store" \
      --memory-budget "$budget" --compress "$compress" --json \
      >"$scratch/ingest.json" 2>"$scratch/time.txt"
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, p, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + p[i]; print s }' "$scratch/time.txt")
    rss=$(awk -F': ' '/Maximum resident set size/ { printf "%.0f", $2 / 1024 }' "$scratch/time.txt")
    jq -r --arg wall "$wall" --arg rss "$rss" \
      '"\(.seconds) \(.input_mb_per_s) \($wall) \(.input_bytes / ($wall | tonumber) / 1e6) \($rss) \(.external) \(.data_bytes)"' \
      "$scratch/ingest.json" >>"$scratch/runs.txt"
  done
  local step_bytes
  step_bytes=$("$voxstore" info --store "$scratch/store" --json | jq -r '.timesteps[0].step_bytes')
  printf "| %s | %s | %s | %.2f | %.0f | %.2f | %.0f | %.0f | %s | %.0f |\n" "$budget" "$compress" \
    "$(awk '{ print ($6 == "true" ? "external" : "in memory") }' "$scratch/runs.txt" | sort -u | paste -sd/)" \
    "$(cut -d' ' -f1 "$scratch/runs.txt" | median)" "$(cut -d' ' -f2 "$scratch/runs.txt" | median)" \
    "$(cut -d' ' -f3 "$scratch/runs.txt" | median)" "$(cut -d' ' -f4 "$scratch/runs.txt" | median)" \
    "$(cut -d' ' -f5 "$scratch/runs.txt" | median)" "$(cut -d' ' -f7 "$scratch/runs.txt" | sort -u | paste -sd/)" \
    "$step_bytes"
  rm -rf "$scratch/store"
}

run 2G none
run 2G zstd
run 256M none
run 256M zstd
echo
echo "input: 1024^3 uint8 rmi t=250, 1073741824 B, warm in the page cache; medians of $repeats runs"
