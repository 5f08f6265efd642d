#!/usr/bin/env bash
# cluster_speedup.sh BUILD_DIR [SCRATCH_PARENT]: the speedup of p = 2 ranks over p = 1 on this
# machine for one isosurface query, with the image compositing time (results in RESULTS.md,
# "## cluster speedup (p = 2 over p = 1)").
#
# A synthetic rmi step (DIMS, default 512,512,512, uint8, step 250 of 270) is ingested with
# --partitions 1 and --partitions 2 into a fresh directory under SCRATCH_PARENT
# (default $TMPDIR or /tmp), deleted on exit. Then RUNS (default 7) rounds, each running, in turn:
#   p1        one process on the 1-partition store (all cores, the single-machine baseline)
#   p1-mpirun mpirun -np 1 on it (Open MPI binds a 1- or 2-rank run's ranks to one core each)
#   p2        mpirun -np 2 on the 2-partition store
#   p2-allcores  the same with --threads $(nproc) per rank (the default before ranks shared the cores)
# `voxstore query --iso ISO (default 128) --io buffered --json` (warm page cache, count only), once
# as is ("count") and once with --image at 1024x1024 ("image", a far view), default threads.
# Printed: the medians per variant of the query's seconds (the slowest rank's under mpirun) and of
# the command's wall time (process and MPI start-up included), and the ratios p1 / p2.
# Also, per round, the machine check: the count query with --threads 1 pinned to core 0 alone, then
# two of them at once pinned to cores 0 and 1, without MPI; 2 x alone / together is the number of
# cores the machine actually gave two independent single-threaded queries (2 on an idle machine).
set -euo pipefail

build=${1:?usage: cluster_speedup.sh BUILD_DIR [SCRATCH_PARENT]}
scratch=$(mktemp -d "${2:-${TMPDIR:-/tmp}}/voxstore-speedup.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
voxstore=$(realpath "$build/tools/voxstore")
dims=${DIMS:-512,512,512}
runs=${RUNS:-7}
iso=${ISO:-128}
mpirun=(mpirun $([[ $(id -u) == 0 ]] && echo --allow-run-as-root))

echo "machine: $(nproc) cores; $(date -u '+%F %H:%M UTC'); voxstore $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown); $(mpirun --version | head -1)"
echo "load before: $(uptime | sed 's/.*load average: //')"

"$voxstore" synth --kind rmi --dims "$dims" --type uint8 --timestep 250 --out "$scratch/rmi.raw" >/dev/null
for p in 1 2; do
  "$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/p$p" --partitions "$p" >/dev/null
done
rm -f "$scratch/rmi.raw"
IFS=, read -r nx ny nz <<<"$dims"
# Far view from zenith 60°, azimuth 30°, 2.5 times the largest side away.
awk -v x="$nx" -v y="$ny" -v z="$nz" 'BEGIN {
  pi = atan2(0, -1); phi = 60 * pi / 180; theta = 30 * pi / 180; m = x > y ? x : y; m = m > z ? m : z; d = 2.5 * m
  cx = x / 2; cy = y / 2; cz = z / 2
  printf "{\"eye\":[%f,%f,%f],\"center\":[%f,%f,%f],\"up\":[0,0,1],\"fovy_deg\":30,\"width\":1024,\"height\":1024}\n",
         cx + d * sin(phi) * cos(theta), cy + d * sin(phi) * sin(theta), cz + d * cos(phi), cx, cy, cz }' > "$scratch/cam.json"

# run VARIANT CONFIG: one query; appends {"variant", "config", "wall", "query"} to results.json.
run() {
  local args=(query --iso "$iso" --io buffered --json) cmd
  [[ $2 == image ]] && args+=(--image "$scratch/$1.png" --camera "$scratch/cam.json")
  case $1 in
    p1) cmd=("$voxstore" "${args[@]}" --store "$scratch/p1") ;;
    p1-mpirun) cmd=("${mpirun[@]}" -np 1 "$voxstore" "${args[@]}" --store "$scratch/p1") ;;
    p2) cmd=("${mpirun[@]}" -np 2 "$voxstore" "${args[@]}" --store "$scratch/p2") ;;
    p2-allcores) cmd=("${mpirun[@]}" -np 2 "$voxstore" "${args[@]}" --store "$scratch/p2" --threads "$(nproc)") ;;
  esac
  local start end line
  start=$(date +%s.%N)
  line=$("${cmd[@]}" 2>"$scratch/stderr" | grep '^{') || { cat "$scratch/stderr" >&2; exit 1; }
  end=$(date +%s.%N)
  jq -c --arg v "$1" --arg c "$2" --argjson wall "$(echo "$end - $start" | bc)" \
    '{variant: $v, config: $c, wall: $wall, query: .}' <<<"$line" >> "$scratch/results.json"
}

# pinned CORE: the count query, one thread, on CORE only; prints its seconds.total.
pinned() {
  taskset -c "$1" "$voxstore" query --iso "$iso" --io buffered --json --threads 1 --store "$scratch/p1" | jq .seconds.total
}

for config in count image; do
  for _ in $(seq "$runs"); do
    for variant in p1 p1-mpirun p2 p2-allcores; do run "$variant" "$config"; done
    if [[ $config == count ]]; then
      alone=$(pinned 0)
      pinned 0 > "$scratch/together0" & pinned 1 > "$scratch/together1"; wait
      echo "{\"alone\": $alone, \"together\": [$(cat "$scratch/together0"), $(cat "$scratch/together1")]}" >> "$scratch/check.json"
    fi
  done
done
echo "load after: $(uptime | sed 's/.*load average: //')"
cmp -s "$scratch/p1.png" "$scratch/p2.png" && echo "p1 and p2 images: identical" || echo "p1 and p2 images: DIFFERENT"
echo

jq -rs --argjson runs "$runs" '
  def median: sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end;
  def ms: . * 1000 | round;
  def med(f): map(f) | median;
  (.[0].query | "rmi \(.active_metacells) active metacells, \(.triangles) triangles; medians of \($runs) runs, ms") as $head
  | group_by(.config)[] as $c
  | ($c | group_by(.variant) | map({key: .[0].variant, value: .}) | from_entries) as $v
  | [$head, "",
     "config \($c[0].config): | variant | total | retrieval | triangulation | output | rasterization | compositing | wall |",
     "|---|---|---|---|---|---|---|---|",
     (["p1", "p1-mpirun", "p2", "p2-allcores"][] as $k | $v[$k]
      | "| \($k) | \(med(.query.seconds.total) | ms) | \(med(.query.seconds.retrieval) | ms) | \(med(.query.seconds.triangulation) | ms) | \(med(.query.seconds.output) | ms) | \(med(.query.seconds.rasterization // 0) | ms) | \(med(.query.seconds.compositing // 0) | ms) | \(med(.wall) | ms) |"),
     (["p1", "p1-mpirun"][] as $k
      | "speedup p2 over \($k): query \(($v[$k] | med(.query.seconds.total)) / ($v.p2 | med(.query.seconds.total)) * 100 | round / 100)x, wall \(($v[$k] | med(.wall)) / ($v.p2 | med(.wall)) * 100 | round / 100)x"),
     ""] | .[]' "$scratch/results.json"
jq -rs 'def median: sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end;
  (map(.alone) | median) as $a | (map(.together | max) | median) as $t
  | "machine check: one pinned single-thread query alone \($a * 1000 | round) ms, two at once on cores 0 and 1 \($t * 1000 | round) ms (slower of the pair, medians): \(2 * $a / $t * 100 | round / 100) effective cores"' "$scratch/check.json"
echo
echo "p2 ranks (medians, ms):"
jq -rs 'def median: sort | if length % 2 == 1 then .[length / 2 | floor] else (.[length / 2 - 1] + .[length / 2]) / 2 end;
  map(select(.variant == "p2")) | group_by(.config)[]
  | .[0].config as $c | [.[].query.ranks] | transpose | to_entries[]
  | .key as $r | .value as $v
  | "  \($c) rank \($r): active \($v[0].active_metacells), triangles \($v[0].triangles), " +
    (["total", "retrieval", "triangulation", "output", "rasterization", "compositing"]
     | map(. as $f | "\($f) \($v | map(.seconds[$f] // 0) | median * 1000 | round)") | join(", "))' "$scratch/results.json"
