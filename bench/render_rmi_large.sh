#!/usr/bin/env bash
# render_rmi_large.sh BUILD_DIR [SCRATCH_PARENT] [BUDGET]: out-of-core isosurface ray casting (issue 6).
#
# rmi 2048 x 2048 x 1920 uint8 (time step 250 of 270, 8.05 GB) is written by `voxstore synth` into a
# fresh directory under SCRATCH_PARENT (default $TMPDIR or /tmp), ingested, the raw file deleted, then rendered at 1024^2 (iso 70, hybrid k = 22, all threads, block
# size auto: 8 far, 4 close) for the six views of §5.6, far and close, with --cache-budget BUDGET
# (default 2G, below the data size), two frames per view in one process: the first pages its blocks in
# from disk (cold: the store's pages are dropped with posix_fadvise(DONTNEED) before), the second runs on what the cache kept. Prints a Markdown row per view: first-frame
# seconds, fps of both frames, and the cache counters of both frames together (misses, prefetched
# blocks, bytes read, evictions). The scratch directory is deleted on exit.
set -euo pipefail

build=${1:?usage: render_rmi_large.sh BUILD_DIR [SCRATCH_PARENT] [BUDGET]}
scratch=$(mktemp -d "${2:-${TMPDIR:-/tmp}}/voxstore-rmi.XXXXXX")
budget=${3:-2G}
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u +%F)"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
start=$(date +%s)
"$voxstore" synth --kind rmi --dims 2048,2048,1920 --timestep 250 --out "$scratch/rmi.raw" >/dev/null
echo "synth: $(($(date +%s) - start)) s"
start=$(date +%s)
"$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/store" --json >"$scratch/ingest.json"
echo "ingest (bricks + blocks of 4^3 and 8^3): $(($(date +%s) - start)) s"
rm -f "$scratch/rmi.raw"
echo "store: $(du -sb "$scratch/store" | cut -f1) B; cache budget $budget"
echo
echo "| view | phi-theta | block | first frame s | fps first | fps second | cache misses | prefetched | read MB | evictions | rays | no-hit |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
# Drops the store's pages from the page cache (posix_fadvise DONTNEED), so every first frame is cold.
cold() {
  python3 -c 'import os, sys
for root, _, files in os.walk(sys.argv[1]):
    for f in files:
        fd = os.open(os.path.join(root, f), os.O_RDONLY); os.fsync(fd)
        os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED); os.close(fd)' "$scratch/store"
}
for view in far close; do
  for phi in 15 45 75; do
    for theta in 22.5 45; do
      cold
      "$voxstore" render --store "$scratch/store" --timestep 0 --mode iso --iso 70 --view $view --phi $phi \
        --theta $theta --size 1024x1024 --cache-budget "$budget" --repeat 2 --out "$scratch/img.png" --json |
        python3 -c '
import json, sys
j = json.loads(sys.stdin.read().strip().splitlines()[-1])
c, (t, warm) = j["cache"], j["frame_seconds"]
cells = [sys.argv[1], sys.argv[2] + "-" + sys.argv[3], j["block_size"], "%.2f" % t, "%.2f" % (1 / t), "%.2f" % (1 / warm), c["misses"],
         c["prefetched"], "%.0f" % (c["bytes_read"] / 1e6), c["evictions"], j["rays"], j["rays_without_hit"]]
print("| " + " | ".join(str(x) for x in cells) + " |")
' $view $phi $theta
    done
  done
done
echo
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
