#!/usr/bin/env python3
"""Isosurface ray casting benchmarks of dissertation §5.6: hybrid (k = 22) vs the octree ray caster
(k = 0), both measured in the same run, on shared data volumes and rmi.

Subcommands (each prints Markdown tables; every render is `voxstore render --store ... --json`, and
times are the renderer's own, phase I + phase II, of warm frames: `--repeat` renders an untimed
first frame that pages the blocks in, under a cache budget (8G) that holds every block of these
volumes; the block files are built by ingest before):
  tables   Tables 5.5/5.6: the six views of §5.6 (phi in {15, 45, 75} x theta in {22.5, 45}), far and
           close, per volume and image size: traversal steps and fps (frames per second averaged over
           the six views) of octree and hybrid; checks that both hit the same number of pixels.
  ksweep   Figure 5.4: fps of the hybrid over k (and k = 0) on one volume, far and close.
  scaling  Table 5.10: hybrid fps averaged over the six views with 1 and 2 threads.
  cachegrind  Table 5.9: valgrind --tool=cachegrind on one small frame, octree vs hybrid, 1 thread:
           data reads and D1 / LL read misses of the whole process (the same volume and setup in both,
           so the difference is the frame's).
  bench    Tables 5.5/5.6/5.10 and Figure 5.4 in one process per volume: `voxstore bench render`
           (the six views, far and close, octree and hybrid, threads 1 and --threads, the --ks sweep,
           median of --repeats warm frames), with the load average before and after.
  sizes    Table 5.3: data, block file, BONO tree and octree bytes of each volume's store.

usage: render_bench.py BUILD_DIR tables|ksweep|scaling|cachegrind|bench|sizes [--data DIR] [--volumes a,b]
                       [--sizes 512,1024] [--threads 2] [--repeats 1] [--k 22] [--ks 1,4,...]
Each volume is ingested once into a store under a scratch directory, deleted at the end.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

# (name, file under --data or "synth:rmi:X,Y,Z", isovalue)
VOLUMES = [
    ("vhf_head_ct", "vhf_head_ct/vhf_head_ct_512x512x234_uint16.raw.zst", 1400),
    ("vhm_hip_ct", "vhm_hip_ct/vhm_hip_ct_512x512x200_uint16.raw.zst", 1400),
    ("ctbunny", "ctbunny/ctbunny_512x512x361_uint16.raw.zst", 1500),
    ("engine", "engine/engine_256x256x128_uint8.raw.zst", 90),
    ("bonsai", "bonsai/bonsai_256x256x256_uint8.raw.zst", 50),
    ("chris_t1_mri", "chris_t1_mri/chris_t1_188x256x190_uint8.raw.zst", 60),
    ("rmi", "synth:rmi:512,512,480", 70),
]
VIEWS = [(phi, theta) for phi in (15, 45, 75) for theta in (22.5, 45)]


def ingest(binary, data, tmp, name, rel):
    """Returns (store, dims) or None when the file is missing."""
    store = os.path.join(tmp, name + ".store")
    if rel.startswith("synth:"):
        _, kind, dims_text = rel.split(":")
        raw = os.path.join(tmp, name + ".raw")
        subprocess.run([binary, "synth", "--kind", kind, "--dims", dims_text, "--timestep", "250", "--out", raw],
                       check=True, capture_output=True)
        source, dims = os.path.join(tmp, name + ".nhdr"), dims_text.replace(",", "×")
    else:
        source = os.path.join(data, rel)
        if not os.path.exists(source):
            return None
        raw, dims = None, rel.split("_")[-2].replace("x", "×")
    subprocess.run([binary, "ingest", "--input", source, "--store", store], check=True, capture_output=True)
    if raw:
        os.unlink(raw)
    return store, dims


def render(binary, store, iso, view, phi, theta, size, k, threads, out, frames):
    cmd = [binary, "render", "--store", store, "--timestep", "0", "--mode", "iso", "--iso", str(iso), "--view", view,
           "--phi", str(phi), "--theta", str(theta), "--size", f"{size}x{size}", "--k", str(k), "--threads",
           str(threads), "--out", out, "--json", "--repeat", str(frames), "--cache-budget", "8G"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1])


def frames(a, store, iso, view, size, k, threads, out):
    """Per view of the six: (median seconds of --repeats warm frames, the last frame's statistics).
    One process per view renders an untimed first frame (paging the blocks in), then the timed ones."""
    result = []
    for phi, theta in VIEWS:
        r = render(a.binary, store, iso, view, phi, theta, size, k, threads, out, 1 + a.repeats)
        result.append((statistics.median(r["frame_seconds"][1:]), r))
    return result


def fps(per_view):
    return len(per_view) / sum(t for t, _ in per_view)


def each_volume(a, tmp):
    for name, rel, iso in VOLUMES:
        if name not in a.volumes.split(","):
            continue
        prepared = ingest(a.binary, a.data, tmp, name, rel)
        if prepared is None:
            print(f"{name}: {rel} missing under {a.data}, skipped", file=sys.stderr)
            continue
        yield name, prepared[1], iso, prepared[0]
        shutil.rmtree(prepared[0])


def cmd_tables(a, tmp, out):
    summary = []
    print("| volume | iso | size | view | phi-theta | block | octree steps | hybrid steps | steps ratio "
          "| rays octree / hybrid | no-hit hybrid | octree s | hybrid s | ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, dims, iso, store in each_volume(a, tmp):
        for size in (int(s) for s in a.sizes.split(",")):
            for view in ("far", "close"):
                f0 = frames(a, store, iso, view, size, 0, a.threads, out)
                f1 = frames(a, store, iso, view, size, a.k, a.threads, out)
                for (phi, theta), (t0, r0), (t1, r1) in zip(VIEWS, f0, f1):
                    h0, h1 = r0["rays"] - r0["rays_without_hit"], r1["rays"] - r1["rays_without_hit"]
                    assert h0 == h1, f"{name} {view} {phi}-{theta}: octree hit {h0} pixels, hybrid {h1}"
                    print(f"| {name} | {iso} | {size}² | {view} | {phi}-{theta} | {r1['block_size']} "
                          f"| {r0['traversal_steps']} | {r1['traversal_steps']} "
                          f"| {r0['traversal_steps'] / max(1, r1['traversal_steps']):.2f} | {r0['rays']} / {r1['rays']} "
                          f"| {r1['rays_without_hit']} | {t0:.3f} | {t1:.3f} | {t0 / t1:.2f} |", flush=True)
                steps = [sum(r["traversal_steps"] for _, r in f) / len(f) for f in (f0, f1)]
                summary.append((f"{name} {dims}", iso, size, view, steps, fps(f0), fps(f1)))
                print(json.dumps({"name": f"render iso {name} {view} {size}^2 fps (octree vs hybrid k={a.k})",
                                  "baseline": fps(f0), "ours": fps(f1), "unit": "fps", "ratio": fps(f1) / fps(f0)}),
                      file=sys.stderr, flush=True)
    print()
    print(f"Averages over the six views ({a.threads} threads):")
    print()
    print("| volume | iso | size | view | octree steps | hybrid steps | steps ratio | fps octree | fps hybrid | ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for vol, iso, size, view, steps, f0, f1 in summary:
        print(f"| {vol} | {iso} | {size}² | {view} | {steps[0]:.0f} | {steps[1]:.0f} | {steps[0] / steps[1]:.2f} "
              f"| {f0:.2f} | {f1:.2f} | {f1 / f0:.2f} |")


def cmd_ksweep(a, tmp, out):
    ks = [0] + [int(k) for k in a.ks.split(",")]
    sizes = [int(s) for s in a.sizes.split(",")]
    print(f"fps averaged over the six views, {a.threads} threads:")
    print()
    print("| volume | size | view | " + " | ".join(f"k={k}" for k in ks) + " |")
    print("|---|---|---|" + "---|" * len(ks))
    for name, dims, iso, store in each_volume(a, tmp):
        for size in sizes:
            for view in ("far", "close"):
                row = [fps(frames(a, store, iso, view, size, k, a.threads, out)) for k in ks]
                print(f"| {name} {dims} | {size}² | {view} | " + " | ".join(f"{x:.2f}" for x in row) + " |", flush=True)


def cmd_scaling(a, tmp, out):
    print(f"hybrid (k = {a.k}) fps averaged over the six views; load before: {os.getloadavg()}")
    print()
    print("| volume | size | view | fps 1 thread | fps 2 threads | speedup | scaling |")
    print("|---|---|---|---|---|---|---|")
    for name, dims, iso, store in each_volume(a, tmp):
        for size in (int(s) for s in a.sizes.split(",")):
            for view in ("far", "close"):
                f = [fps(frames(a, store, iso, view, size, a.k, t, out)) for t in (1, 2)]
                print(f"| {name} {dims} | {size}² | {view} | {f[0]:.2f} | {f[1]:.2f} | {f[1] / f[0]:.2f} "
                      f"| {100 * f[1] / f[0] / 2:.0f} % |", flush=True)
    print(f"\nload after: {os.getloadavg()}")


def cmd_cachegrind(a, tmp, out):
    size = int(a.sizes.split(",")[0])
    print(f"valgrind --tool=cachegrind --cache-sim=yes, {size}², 1 thread, view (45, 22.5), whole process:")
    print()
    print("| volume | view | method | data reads (Dr) | D1 read misses | LL read misses | D1 miss rate |")
    print("|---|---|---|---|---|---|---|")
    for name, dims, iso, store in each_volume(a, tmp):
        for view in ("far", "close"):
            for label, k in (("octree k=0", 0), (f"hybrid k={a.k}", a.k)):
                cg = os.path.join(tmp, "cg.out")
                cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=yes", f"--cachegrind-out-file={cg}", a.binary,
                       "render", "--store", store, "--timestep", "0", "--mode", "iso", "--iso", str(iso), "--view",
                       view, "--phi", "45", "--theta", "22.5", "--size", f"{size}x{size}", "--k", str(k),
                       "--threads", "1", "--cache-budget", "8G", "--out", out]
                res = subprocess.run(cmd, check=True, capture_output=True, text=True)
                counts = {}
                for key in ("D1  misses", "LLd misses", "D   refs"):
                    m = re.search(re.escape(key) + r":\s+([\d,]+)\s+\(\s*([\d,]+) rd", res.stderr)
                    counts[key] = int(m.group(2).replace(",", ""))
                dr = counts["D   refs"]
                print(f"| {name} {dims} | {view} | {label} | {dr:,} | {counts['D1  misses']:,} "
                      f"| {counts['LLd misses']:,} | {100 * counts['D1  misses'] / dr:.2f} % |", flush=True)


def load():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def cmd_bench(a, tmp, out):
    threads = "1" if a.threads == 1 else f"1,{a.threads}"
    for name, dims, iso, store in each_volume(a, tmp):
        print(f"## {name} {dims}, iso {iso} ({load()})\n", flush=True)
        subprocess.run([a.binary, "bench", "render", "--store", store, "--iso", str(iso), "--sizes", a.sizes,
                        "--threads", threads, "--k", str(a.k), "--ks", a.ks, "--repeats", str(a.repeats),
                        "--cache-budget", "8G"], check=True)
        print(f"\n({load()})\n", flush=True)


def cmd_sizes(a, tmp, out):
    print("| volume | data bytes | b | block file bytes | BONO bytes | octree bytes | spatial index file | "
          "BONO % of data | octrees % of data |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, dims, iso, store in each_volume(a, tmp):
        info = json.loads(subprocess.run([a.binary, "info", "--store", store, "--json"], check=True,
                                         capture_output=True, text=True).stdout)
        step = info["timesteps"][0]
        data = 2 if info["type"] in ("uint16", "int16") else 4 if info["type"] == "float32" else 1
        for d in info["dims"]:
            data *= d
        directory = os.path.join(store, step["directory"])
        for b in (4, 8):
            blocks = os.path.getsize(os.path.join(directory, f"blocks{b}.vxb"))
            spatial = os.path.getsize(os.path.join(directory, f"spatial{b}.vxs"))
            bono, octrees = step[f"bono_bytes_{b}"], step[f"octree_bytes_{b}"]
            print(f"| {name} {dims} {info['type']} | {data} | {b} | {blocks} | {bono} | {octrees} | {spatial} | "
                  f"{100 * bono / data:.1f} % | {100 * octrees / data:.1f} % |")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("build")
    p.add_argument("what", choices=["tables", "ksweep", "scaling", "cachegrind", "bench", "sizes"])
    p.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared",
                                                  "data"))
    p.add_argument("--volumes", default=",".join(v[0] for v in VOLUMES))
    p.add_argument("--sizes", default="512,1024")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--k", type=int, default=22)
    p.add_argument("--ks", default="1,4,8,16,22,32,64")
    a = p.parse_args()
    a.binary = os.path.join(a.build, "tools", "voxstore")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "img.exr")
        {"tables": cmd_tables, "ksweep": cmd_ksweep, "scaling": cmd_scaling, "cachegrind": cmd_cachegrind,
         "bench": cmd_bench, "sizes": cmd_sizes}[a.what](a, tmp, out)


if __name__ == "__main__":
    main()
