#!/usr/bin/env bash
# larger_than_memory.sh BUILD_DIR [SCRATCH_PARENT] [DIMS] [INGEST_BUDGET]: one step larger than this
# machine's memory, end to end with the default budgets (issue 14); INGEST_BUDGET (e.g. 6G) replaces
# the ingest's default --memory-budget, whose refusal (if any) is printed first.
#
# `voxstore synth --kind rmi` (time step 250 of 270; DIMS default 4096,4096,2048 uint8 = 34.4 GB) is
# written into a fresh directory under SCRATCH_PARENT (default $TMPDIR or /tmp), ingested (default
# --memory-budget), the raw file deleted; then, each command a process of its own with the store's
# pages dropped first (vm/drop_caches when root: cold), queried at three isovalues (count only),
# rendered at 1024² (iso 70 and DVR with the rmi preset, far and close views, one frame each), and a
# 512³ box from the middle extracted. Prints a Markdown row per command: seconds, peak RSS (GNU
# time's maximum resident set size of the command alone), bytes read from the store, the bytes the
# command needed (a query: its active metacells' records; a render: the blocks it decoded; an
# extract: the box), and their ratio. The scratch directory is deleted on exit.
set -euo pipefail

build=${1:?usage: larger_than_memory.sh BUILD_DIR [SCRATCH_PARENT] [DIMS] [INGEST_BUDGET]}
scratch=$(mktemp -d "${2:-${TMPDIR:-/tmp}}/voxstore-ltm.XXXXXX")
dims=${3:-4096,4096,2048}
ingest_budget=${4:-}
trap 'rm -rf "$scratch"' EXIT
voxstore=$(cd "$build/tools" && pwd)/voxstore

drop_caches() {  # cold: nothing of the store in the page cache (needs root; else says so once)
  sync
  if [ -w /proc/sys/vm/drop_caches ]; then echo 3 >/proc/sys/vm/drop_caches; else echo "(page cache not dropped: not root)" >&2; fi
}

measure() {  # measure LABEL JSON_FIELDS COMMAND...: runs COMMAND cold, prints one table row
  local label=$1 fields=$2
  shift 2
  drop_caches
  /usr/bin/time -f '%e %M' -o "$scratch/time" "$@" >"$scratch/out.json"
  read -r seconds rss_kib <"$scratch/time"
  /usr/bin/python3 - "$label" "$fields" "$seconds" "$rss_kib" "$scratch/out.json" <<'PY'
import json, sys
label, fields, seconds, rss_kib, path = sys.argv[1:]
lines = [l for l in open(path).read().splitlines() if l.startswith("{")]
d = json.loads(lines[-1]) if lines else {}
def get(key):
    for part in key.split("."):
        d_ = get.d.get(part) if isinstance(get.d, dict) else None
        get.d = d_
    v, get.d = get.d, d
    return v
get.d = d
read_key, needed_key = (fields.split(",") + ["", ""])[:2]
read = get(read_key) if read_key else None
needed = get(needed_key) if needed_key else None
if needed_key and needed_key.isdigit():
    needed = int(needed_key)
ratio = f"{read / needed:.2f}" if read and needed else ""
mb = lambda v: f"{v / 1e6:,.1f}" if isinstance(v, (int, float)) else ""
extra = f"{d['triangles']:,} triangles" if "triangles" in d else ""
print(f"| {label} | {float(seconds):.1f} | {int(rss_kib) / 1024:,.0f} | {mb(read)} | {mb(needed)} | {ratio} | {extra} |", flush=True)
PY
}

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u '+%F %H:%M UTC')"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg); step: rmi $dims uint8"
start=$(date +%s)
"$voxstore" synth --kind rmi --dims "$dims" --timestep 250 --out "$scratch/rmi.raw" >/dev/null
echo "synth: $(($(date +%s) - start)) s, $(stat -c %s "$scratch/rmi.raw") B"
echo
echo "| command | seconds | peak RSS MiB | read MB | needed MB | read / needed | |"
echo "|---|---|---|---|---|---|---|"
if [ -n "$ingest_budget" ]; then
  echo "| ingest, default budget | $("$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/store" 2>&1 | tail -n 1) | | | | | |"
  measure "ingest (--memory-budget $ingest_budget)" "" "$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/store" \
    --memory-budget "$ingest_budget" --json
else
  measure "ingest (default budget)" "" "$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/store" --json
fi
rm -f "$scratch/rmi.raw"
for iso in 40 128 200; do
  measure "query iso $iso" "bytes_read,active_bytes" "$voxstore" query --store "$scratch/store" --iso "$iso" --count-only --json
done
for view in far close; do
  measure "render iso 70 $view 1024²" "cache.file_bytes_read,cache.bytes_read" "$voxstore" render --store "$scratch/store" \
    --timestep 0 --mode iso --iso 70 --view "$view" --size 1024x1024 --out "$scratch/iso-$view.png" --json
  measure "render dvr rmi $view 1024²" "cache.file_bytes_read,cache.bytes_read" "$voxstore" render --store "$scratch/store" \
    --timestep 0 --mode dvr --tf preset:rmi --view "$view" --size 1024x1024 --out "$scratch/dvr-$view.png" --json
done
IFS=, read -r nx ny nz <<<"$dims"
x0=$((nx / 2 - 256)) y0=$((ny / 2 - 256)) z0=$((nz / 2 - 256))
measure "extract 512³ box" "" "$voxstore" extract --store "$scratch/store" --timestep 0 \
  --box "$x0,$y0,$z0:$((x0 + 512)),$((y0 + 512)),$((z0 + 512))" --out "$scratch/box.raw"
echo
echo "store: $(du -sb "$scratch/store" | cut -f1) B"
