#!/usr/bin/env bash
# query_goals.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]: the three query goals of issue 4 in one run
# (results in RESULTS.md, "## query", "Goals: before/after"):
#   (a) cold-cache retrieval vs the raw device: `voxstore bench io` on a 1024^3 uint8 rmi store
#       (step 250 of 270), isovalues 10:210:100, medians of 5; the brick reader's
#       default requests in flight and --query-depth 32, each against one request in flight;
#   (b), (c) triangles/s vs vtkFlyingEdges3D with 2 threads, dense and sparse isovalues:
#       bench/query_vs_vtk.py (run with /usr/bin/python3, Debian's python3-vtk9), medians of 7.
# BUILD_DIR holds a Release build of the voxstore target. Scratch files go to a fresh directory
# under SCRATCH_PARENT (default $TMPDIR or /tmp), deleted on exit.
set -euo pipefail

build=${1:?usage: query_goals.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]}
data=${2:?usage: query_goals.sh BUILD_DIR DATA_DIR [SCRATCH_PARENT]}
parent=${3:-${TMPDIR:-/tmp}}
scratch=$(mktemp -d "$parent/voxstore-query-goals.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
voxstore=$build/tools/voxstore

echo "machine: $(nproc) cores, $(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo); $(date -u '+%F %H:%M') UTC"
echo "voxstore: $(git -C "$(dirname "$0")" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"

"$voxstore" synth --kind rmi --dims 1024,1024,1024 --timestep 250 --out "$scratch/rmi.raw" >/dev/null
"$voxstore" ingest --input "$scratch/rmi.nhdr" --store "$scratch/rmi" >/dev/null
rm -f "$scratch/rmi.raw" "$scratch/rmi.nhdr"
echo
echo "(a) bench io --store <rmi 1024^3> --iso 10:210:100 --repeats 5"
"$voxstore" bench io --store "$scratch/rmi" --iso 10:210:100 --repeats 5
echo "(a) the same with --query-depth 32"
"$voxstore" bench io --store "$scratch/rmi" --iso 10:210:100 --repeats 5 --query-depth 32
rm -rf "$scratch/rmi"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "(b), (c) query_vs_vtk.py --repeats 7"
/usr/bin/python3 "$(dirname "$0")/query_vs_vtk.py" "$build" "$data" --scratch "$scratch" --repeats 7
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
