#!/usr/bin/env bash
# query_tables.sh BUILD_DIR [SCRATCH_PARENT] [ISO_SWEEP] [REPEATS]: Table 4.4 (single-node query
# performance over an isovalue sweep) on the largest rmi step, plus `voxstore bench io` and
# `voxstore bench query` on the same store (results in RESULTS.md, "## query (Tables 4.4, 4.5, goals)").
# Table 4.5 (16 time steps) is query_table45.sh.
#
# BUILD_DIR holds a Release build of the voxstore target. Files go to a fresh directory under
# SCRATCH_PARENT (default $TMPDIR or /tmp), deleted on exit. The volume is 2048x2048x1920 uint8 rmi
# step 250 of 270 (7.5 GiB, the dissertation's §4.7.3 step; 1024^3 when the scratch file system lacks
# room); the raw file is deleted before the queries.
#   1. ISO_SWEEP (default 10:210:40) with --count-only, cold cache (--io direct: O_DIRECT brick reads),
#      REPEATS (default 3) runs of the whole sweep, each its own process; medians per isovalue;
#      peak RSS (max over the runs) from /usr/bin/time -v vs the query's default --memory-budget 1G;
#   2. one query at λ = 70 writing a PLY mesh to the scratch directory (deleted afterwards);
#   3. `voxstore bench io` (raw O_DIRECT read bandwidth of the device vs cold-cache retrieval);
#   4. `voxstore bench query` (indexed query vs full scan of the stored metacells in memory).
# Retrieval runs in a reader thread that feeds the triangulation through a bounded queue, so its
# seconds include waiting for the consumer; bench io measures retrieval alone.
set -euo pipefail

build=${1:?usage: query_tables.sh BUILD_DIR [SCRATCH_PARENT] [ISO_SWEEP] [REPEATS]}
scratch=$(mktemp -d "${2:-${TMPDIR:-/tmp}}/voxstore-query-tables.XXXXXX")
sweep=${3:-10:210:40}
repeats=${4:-3}
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
peak_rss() { awk -F': ' '/Maximum resident set size/ { printf "%.0f", $2 / 1024 }' "$1"; }
wall() { awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, p, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + p[i]; print s }' "$1"; }

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u +%F)"
echo "voxstore: $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown)"

dims=2048,2048,1920
if (($(df -B1 --output=avail "$scratch" | tail -1) < 2048 * 2048 * 1920 * 2)); then
  dims=1024,1024,1024
fi
"$voxstore" synth --kind rmi --dims "$dims" --timestep 250 --out "$scratch/rmi.raw" >/dev/null
"$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/rmi" >/dev/null
rm -f "$scratch/rmi.raw" "$scratch/rmi.nhdr"
store=$scratch/rmi
"$voxstore" info --store "$store" --json | jq -r '"store: rmi \(.dims | map(tostring) | join("x")) \(.type) t=250/270, \(.timesteps[0].metacells) stored metacells, data \(.timesteps[0].data_bytes) B, index \(.timesteps[0].index_bytes) B"'

# 1. Table 4.4.
for ((r = 0; r < repeats; ++r)); do
  /usr/bin/time -v "$voxstore" query --store "$store" --iso "$sweep" --count-only --io direct --json \
    >"$scratch/sweep$r.json" 2>"$scratch/time$r.txt"
done
echo
echo "Table 4.4: --iso $sweep --count-only --io direct (cold), medians of $repeats runs"
echo
echo "| iso | triangles | active MC | retrieval s | triangulation s | total s | Mtri/s (total) | read MB/s (retrieval) | bytes_read / active_bytes | requests |"
echo "|---|---|---|---|---|---|---|---|---|---|"
cat "$scratch"/sweep*.json | jq -r '[.iso, .triangles, .active_metacells, .seconds.retrieval, .seconds.triangulation,
    .seconds.total, .bytes_read, .active_bytes, .requests] | @tsv' >"$scratch/sweep.tsv"
for iso in $(cut -f1 "$scratch/sweep.tsv" | sort -gu); do
  awk -F'\t' -v iso="$iso" '$1 == iso' "$scratch/sweep.tsv" >"$scratch/one.tsv"
  col() { cut -f"$1" "$scratch/one.tsv" | median; }
  tris=$(col 2) total=$(col 6) retr=$(col 4) bytes=$(col 7)
  awk -v iso="$iso" -v t="$tris" -v a="$(col 3)" -v r="$retr" -v g="$(col 5)" -v s="$total" -v b="$bytes" \
    -v ab="$(col 8)" -v q="$(col 9)" 'BEGIN { printf "| %g | %d | %d | %.2f | %.2f | %.2f | %.2f | %.1f | %.3f | %d |\n",
      iso, t, a, r, g, s, t / s / 1e6, b / r / 1e6, b / ab, q }'
done
rss=0
for ((r = 0; r < repeats; ++r)); do rss=$(($(peak_rss "$scratch/time$r.txt") > rss ? $(peak_rss "$scratch/time$r.txt") : rss)); done
echo
echo "peak RSS of the sweep processes: $rss MiB (query --memory-budget default 1G = 1024 MiB)"

# 2. One query writing a PLY mesh.
/usr/bin/time -v "$voxstore" query --store "$store" --iso 70 --out "$scratch/mesh.ply" --io direct --json \
  >"$scratch/ply.json" 2>"$scratch/time_ply.txt"
jq -r --arg size "$(stat -c %s "$scratch/mesh.ply")" --arg rss "$(peak_rss "$scratch/time_ply.txt")" --arg wall "$(wall "$scratch/time_ply.txt")" \
  '"PLY at iso \(.iso): \(.triangles) triangles, \(.vertices) vertices, \($size) B; seconds retrieval \(.seconds.retrieval * 100 | round / 100), triangulation \(.seconds.triangulation * 100 | round / 100), output \(.seconds.output * 100 | round / 100), total \(.seconds.total * 100 | round / 100) (wall \($wall)); peak RSS \($rss) MiB"' \
  "$scratch/ply.json"
rm -f "$scratch/mesh.ply"

# 3. + 4. The product's own paired benchmarks.
echo
echo "bench io --iso 10:210:100 (medians of 3):"
/usr/bin/time -v "$voxstore" bench io --store "$store" --iso 10:210:100 --json >"$scratch/io.json" 2>"$scratch/time_io.txt"
jq -c . "$scratch/io.json"
echo "bench query --iso 70,250 (medians of 3):"
/usr/bin/time -v "$voxstore" bench query --store "$store" --iso 70,250 --json >"$scratch/bq.json" 2>"$scratch/time_bq.txt"
jq -c . "$scratch/bq.json"
echo "peak RSS: bench io $(peak_rss "$scratch/time_io.txt") MiB, bench query $(peak_rss "$scratch/time_bq.txt") MiB"
