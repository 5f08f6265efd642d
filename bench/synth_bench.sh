#!/usr/bin/env bash
# synth_bench.sh BUILD_DIR [SCRATCH_PARENT]: generation speed of `voxstore synth` (results in RESULTS.md, "## synth").
#
# BUILD_DIR is a Release build with benchmarks on (targets voxstore and synth_bench). Files go to a
# fresh directory under SCRATCH_PARENT (default $TMPDIR or /tmp), deleted on exit. Measures:
#   1. 1024^3 uint8 rmi (time step 250 of 270), compute only (synth_bench: output discarded in memory);
#   2. the same written to a file by `voxstore synth` (includes the final fsync);
#   3. 2048x2048x1920 uint8 rmi (7.5 GB, the dissertation's RMI step): written to a file when the
#      scratch file system has room, else compute only; peak RSS from /usr/bin/time -v.
set -euo pipefail

build=${1:?usage: synth_bench.sh BUILD_DIR [SCRATCH_PARENT]}
scratch=$(mktemp -d "${2:-${TMPDIR:-/tmp}}/voxstore-synth-bench.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore
bench=$build/bench/synth_bench

# Runs a command under /usr/bin/time -v; prints "<wall seconds> <CPU seconds> <peak RSS MiB>".
timed() {
  /usr/bin/time -v "$@" >"$scratch/stdout.txt" 2>"$scratch/time.txt"
  awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, p, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + p[i] }
              /User time|System time/ { cpu += $2 }
              /Maximum resident set size/ { rss = $2 / 1024 }
              END { printf "%.2f %.2f %.0f\n", s, cpu, rss }' "$scratch/time.txt"
}

report() {  # label bytes wall_seconds cpu_seconds rss_mib
  awk -v l="$1" -v b="$2" -v s="$3" -v c="$4" -v r="$5" \
    'BEGIN { printf "%-58s %7.1f s %7.1f MB/s  CPU %7.1f s  peak RSS %5d MiB\n", l, s, b / 1e6 / s, c, r }'
}

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u +%F)"
echo "load average at start: $(cut -d" " -f1-3 /proc/loadavg) (other jobs share these cores: compare CPU seconds)"

read -r s c r < <(timed "$bench" --kind rmi --dims 1024,1024,1024 --timestep 250)
echo "  $(cat "$scratch/stdout.txt")"
report "1024^3 uint8 rmi t=250, compute only (synth_bench)" 1073741824 "$s" "$c" "$r"

read -r s c r < <(timed "$voxstore" synth --kind rmi --dims 1024,1024,1024 --timestep 250 --out "$scratch/rmi1024.raw")
report "1024^3 uint8 rmi t=250, voxstore synth to a file" 1073741824 "$s" "$c" "$r"
rm -f "$scratch"/rmi1024.*

big=$((2048 * 2048 * 1920))
avail=$(df -B1 --output=avail "$scratch" | tail -1)
if ((avail > big + big / 5)); then
  read -r s c r < <(timed "$voxstore" synth --kind rmi --dims 2048,2048,1920 --timestep 250 --out "$scratch/rmi2048.raw")
  report "2048x2048x1920 uint8 rmi t=250, voxstore synth to a file" "$big" "$s" "$c" "$r"
  rm -f "$scratch"/rmi2048.*
else
  echo "  (only $((avail >> 30)) GiB free under $scratch: 2048x2048x1920 measured compute only)"
fi
read -r s c r < <(timed "$bench" --kind rmi --dims 2048,2048,1920 --timestep 250)
echo "  $(cat "$scratch/stdout.txt")"
report "2048x2048x1920 uint8 rmi t=250, compute only (synth_bench)" "$big" "$s" "$c" "$r"
echo "load average at end: $(cut -d" " -f1-3 /proc/loadavg)"
