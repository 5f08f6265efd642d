#!/usr/bin/env python3
"""Hybrid ray caster vs octree ray caster (k = 0) on the six views of dissertation §5.6.

Runs `voxstore render --json` for each view (far/close x (phi, theta) in {15, 45, 75} x {22.5, 45}),
each method and each thread count, takes the median of --repeats runs, checks that both methods hit
the same number of pixels (tests/render compares the images pixel for pixel), and prints a Markdown
table. Timings are the renderer's own (phase I + phase II), without building the block file.

usage: render_bench.py VOXSTORE INPUT ISO [--size 512x512] [--threads 1,2] [--repeats 3]
"""
import argparse
import json
import statistics
import subprocess
import tempfile

VIEWS = [(phi, theta) for phi in (15, 45, 75) for theta in (22.5, 45)]


def render(binary, volume, iso, view, phi, theta, size, k, threads, out):
    cmd = [binary, "render", "--input", volume, "--mode", "iso", "--iso", str(iso), "--view", view,
           "--phi", str(phi), "--theta", str(theta), "--size", size, "--k", str(k), "--threads",
           str(threads), "--out", out, "--json"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("binary")
    p.add_argument("input")
    p.add_argument("iso", type=float)
    p.add_argument("--size", default="512x512")
    p.add_argument("--threads", default="1,2")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--k", type=int, default=22)
    a = p.parse_args()
    print("| view | phi-theta | threads | block | octree s | hybrid s | ratio | octree steps | hybrid steps |"
          " rays octree / hybrid | no-hit hybrid |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for view in ("far", "close"):
            for phi, theta in VIEWS:
                for threads in (int(t) for t in a.threads.split(",")):
                    runs = {}
                    for k in (0, a.k):
                        rs = [render(a.binary, a.input, a.iso, view, phi, theta, a.size, k, threads,
                                     f"{tmp}/k{k}.exr") for _ in range(a.repeats)]
                        runs[k] = (statistics.median(r["seconds"]["total"] for r in rs), rs[0])
                    (t0, r0), (t1, r1) = runs[0], runs[a.k]
                    hits0 = r0["rays"] - r0["rays_without_hit"]
                    hits1 = r1["rays"] - r1["rays_without_hit"]
                    assert hits0 == hits1, f"{view} {phi}-{theta}: octree hit {hits0} pixels, hybrid {hits1}"
                    print(f"| {view} | {phi}-{theta} | {threads} | {r1['block_size']} | {t0:.3f} | {t1:.3f} |"
                          f" {t0 / t1:.2f} | {r0['traversal_steps']} | {r1['traversal_steps']} |"
                          f" {r0['rays']} / {r1['rays']} | {r1['rays_without_hit']} |", flush=True)


if __name__ == "__main__":
    main()
