#!/usr/bin/env bash
# query_before_after.sh BASE_BUILD NEW_BUILD DATA_DIR [SCRATCH_PARENT]: the same query workloads on
# two Release builds of voxstore, alternating per repeat so that load hits both alike (results in
# RESULTS.md, "## query", "Goals, round 2" and "round 3"). Each build reads stores it ingested
# itself (the index format may differ between them):
#   cold retrieval: `bench io` on a 1024^3 uint8 rmi store (step 250 of 270),
#       isovalues 10:210:100, 3 repeats per call, 5 alternating calls per build (median of the calls);
#   warm queries: vhm_hip_ct at λ = 1000, 1500, 2000 (`query --io mmap --count-only --threads 2`),
#       9 alternating runs per build, median seconds.total;
#   load-independent: per build, requests and bytes_read / active_bytes of the rmi queries.
# Scratch files go to a fresh directory under SCRATCH_PARENT (default $TMPDIR or /tmp), deleted on exit.
set -euo pipefail

base=${1:?usage: query_before_after.sh BASE_BUILD NEW_BUILD DATA_DIR [SCRATCH_PARENT]}
new=${2:?usage: query_before_after.sh BASE_BUILD NEW_BUILD DATA_DIR [SCRATCH_PARENT]}
data=${3:?usage: query_before_after.sh BASE_BUILD NEW_BUILD DATA_DIR [SCRATCH_PARENT]}
parent=${4:-${TMPDIR:-/tmp}}
scratch=$(mktemp -d "$parent/voxstore-before-after.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
voxstore=$new/tools/voxstore

echo "machine: $(nproc) cores; $(date -u '+%F %H:%M') UTC; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$voxstore" synth --kind rmi --dims 1024,1024,1024 --timestep 250 --out "$scratch/rmi.raw" >/dev/null
zstd -q -d -f "$data/vhm_hip_ct/vhm_hip_ct_512x512x200_uint16.raw.zst" -o "$scratch/hip.raw"
for name in before after; do
  exe=$base/tools/voxstore
  [ "$name" = after ] && exe=$voxstore
  "$exe" ingest --input "$scratch/rmi.nhdr" --store "$scratch/rmi_$name" >/dev/null
  "$exe" ingest --input "$scratch/hip.raw" --dims 512,512,200 --type uint16 --store "$scratch/hip_$name" \
    >/dev/null
done
rm -f "$scratch/rmi.raw" "$scratch/rmi.nhdr" "$scratch/hip.raw"

/usr/bin/python3 - "$base/tools/voxstore" "$voxstore" "$scratch" <<'PY'
import json, statistics, subprocess, sys
builds = {"before": sys.argv[1], "after": sys.argv[2]}
scratch = sys.argv[3]

def run(args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout

io = {name: {"raw": [], "ours": []} for name in builds}
for _ in range(5):
    for name, exe in builds.items():
        pair = json.loads(run([exe, "bench", "io", "--store", f"{scratch}/rmi_{name}", "--iso", "10:210:100",
                               "--repeats", "3", "--json"]).splitlines()[0])
        io[name]["raw"].append(pair["baseline"])
        io[name]["ours"].append(pair["ours"])
print("| build | raw device MB/s (its own bench io) | query retrieval MB/s | ratio |")
print("|---|---|---|---|")
for name in builds:
    raw, ours = statistics.median(io[name]["raw"]), statistics.median(io[name]["ours"])
    print(f"| {name} | {raw:.0f} | {ours:.0f} | {ours / raw:.2f} |")
print()
print("| vhm_hip_ct iso | triangles | before s | after s | before / after |")
print("|---|---|---|---|---|")
for iso in (1000, 1500, 2000):
    seconds = {name: [] for name in builds}
    counts = set()
    for _ in range(9):
        for name, exe in builds.items():
            out = json.loads(run([exe, "query", "--store", f"{scratch}/hip_{name}", "--iso", str(iso), "--io", "mmap",
                                  "--count-only", "--threads", "2", "--json"]).splitlines()[0])
            seconds[name].append(out["seconds"]["total"])
            counts.add((out["triangles"], out["vertices"]))
    if len(counts) != 1:
        sys.exit(f"iso {iso}: the builds disagree on the mesh: {counts}")
    b, a = statistics.median(seconds["before"]), statistics.median(seconds["after"])
    print(f"| {iso} | {counts.pop()[0]} | {b:.4f} | {a:.4f} | {b / a:.2f} |")
print()
print("| rmi iso | active metacells | before requests | after requests | before bytes / active | after bytes / active |")
print("|---|---|---|---|---|---|")
for iso in (10, 110, 210):
    out = {name: json.loads(run([exe, "query", "--store", f"{scratch}/rmi_{name}", "--iso", str(iso),
                                 "--count-only", "--json"]).splitlines()[0]) for name, exe in builds.items()}
    b, a = out["before"], out["after"]
    if (b["triangles"], b["active_metacells"]) != (a["triangles"], a["active_metacells"]):
        sys.exit(f"rmi iso {iso}: the builds disagree on the mesh")
    ratio = {name: o["bytes_read"] / o["active_bytes"] for name, o in out.items()}
    print(f"| {iso} | {a['active_metacells']} | {b['requests']} | {a['requests']} | {ratio['before']:.3f} | "
          f"{ratio['after']:.3f} |")
PY
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
