#!/usr/bin/env bash
# Ingest time and time to the first DVR frame with a 2D transfer function, before and after the
# step summaries (value histogram + per-metacell gradient ranges written at ingest):
#   bench/summaries_bench.sh BASE_VOXSTORE NEW_VOXSTORE SCRATCH [DIMS]
# BASE_VOXSTORE is a build without the summaries (its DVR path computes the gradient ranges by a
# pass over every block before the first frame). Each measurement is one process, timed by wall
# clock; the two binaries alternate, 3 rounds, and the medians and ratios are printed. The frames
# of both are compared pixel for pixel (bench/png_pixels.py).
set -euo pipefail
base=$1 new=$2 scratch=$3 dims=${4:-512,512,512}
mkdir -p "$scratch"
here=$(cd "$(dirname "$0")" && pwd)
vol="$scratch/rmi.raw"
[ -f "$vol" ] || "$new" synth --kind rmi --dims "$dims" --out "$vol" >/dev/null
tf="$scratch/tf2d.json"
cat >"$tf" <<'JSON'
{"type":"2d","widgets":[
 {"kind":"gaussian","center":[170,20],"width":[30,15],"color":[1,0.5,0.2],"opacity":0.6},
 {"kind":"box","value":[60,90],"gradient":[0,1e9],"color":[0.2,0.4,1],"opacity":0.05}]}
JSON
wall() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N); echo "$t1 - $t0" | bc -l; }
median() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
declare -A ingest frame
for round in 1 2 3; do
  for who in base new; do
    bin=${!who}
    rm -rf "$scratch/store_$who"
    ingest[$who]+=" $(wall "$bin" ingest --input "${vol%.raw}.nhdr" --store "$scratch/store_$who")"
    sync
    frame[$who]+=" $(wall "$bin" render --store "$scratch/store_$who" --timestep 0 --mode dvr --tf "$tf" \
      --view far --size 512x512 --out "$scratch/frame_$who.png")"
  done
done
PYTHONPATH="$here" python3 -c '
import sys, png_pixels
a, b = (png_pixels.read_rgba(p) for p in sys.argv[1:3])
diff = max((abs(x - y) for x, y in zip(a[2], b[2])), default=0)
print("frames:", "identical pixels" if a == b else f"differ, max channel difference {diff}")' \
  "$scratch/frame_base.png" "$scratch/frame_new.png"
for what in ingest frame; do
  declare -n table=$what
  b=$(median ${table[base]}) n=$(median ${table[new]})
  printf '%s: base %s (median of%s) new %s (median of%s) new/base %.3f\n' "$what" "$b" "${table[base]}" "$n" \
    "${table[new]}" "$(echo "$n / $b" | bc -l)"
done
"$new" info --store "$scratch/store_new" --timestep 0 --json | python3 -c '
import json, sys
s = json.load(sys.stdin)["timesteps"][0]
print("new step files:", s["files"], "step bytes", s["step_bytes"])'
