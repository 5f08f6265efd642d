#!/usr/bin/env python3
"""Before/after comparison of two voxstore builds in one run: DVR fps (hybrid k and k = 0) on the
given volumes of dvr_bench.py at one image size, VTK's vtkFixedPointVolumeRayCastMapper on the same
frames, and 1 -> 2 thread scaling of the hybrid DVR frame. The two binaries alternate per view and
setting, so both see the same machine load. For every view and setting it compares the two binaries'
images (the largest channel difference of the 8-bit PNGs) and reports the composited samples per
second of one core in the hybrid frame.

Usage: bench/dvr_before_after.py BEFORE_BINARY AFTER_BINARY [--data DIR] [--volumes engine,chris_t1_mri]
                                 [--size 512] [--k 55] [--views 3] [--repeats 3] [--no-vtk]
Prints the Markdown table (fps = views / sum of per-view median warm-frame seconds).
"""
import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dvr_bench  # noqa: E402
import png_pixels  # noqa: E402


def fps(seconds):
    return len(seconds) / sum(seconds)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared",
                                                  "data"))
    p.add_argument("--volumes", default="engine,chris_t1_mri")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--k", type=int, default=55)
    p.add_argument("--views", type=int, default=3)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--no-vtk", action="store_true")
    a = p.parse_args()
    views = dvr_bench.VIEWS[:a.views]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out = {label: os.path.join(tmp, label + ".png") for label in ("before", "after")}
        for name, type_name, raw, dims, store, tf, points, step in dvr_bench.prepared_volumes(
                a.after, a.data, tmp, a.volumes.split(",")):
            fig, differences, samples = {}, [], {}
            for k, threads in ((a.k, 2), (0, 2), (a.k, 1)):
                seconds = {"before": [], "after": []}
                for view in views:
                    for label, binary in (("before", a.before), ("after", a.after)):
                        s, stats = dvr_bench.measure(binary, store, tf, step, a.size, k, threads, [view], a.repeats,
                                                     out[label])
                        seconds[label] += s
                        samples[(label, k, threads)] = samples.get((label, k, threads), 0) + \
                            stats[0]["composition_steps"]
                    differences.append(png_pixels.max_channel_difference(out["before"], out["after"]))
                for label in seconds:
                    fig[(label, k, threads)] = fps(seconds[label])
                    # composited samples per second of one core: samples of all views / their seconds / threads
                    fig[(label, k, threads, "cp")] = samples[(label, k, threads)] / sum(seconds[label]) / threads
            vtk = None if a.no_vtk else dvr_bench.vtk_seconds(raw, dims, type_name, points, step, a.size, 2, views,
                                                              a.repeats)
            vtk_fps = fps(vtk) if vtk else None
            rows.append((name, dims, fig, vtk_fps, max(differences)))
    print(f"| volume | size | fps k={a.k} before / after | ratio | fps k=0 before / after | "
          f"fps 1 thread before / after | scaling 1->2 before / after | VTK fps | after / VTK | "
          f"CP M/s per core before / after | max PNG difference (1/255) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, dims, f, vtk_fps, difference in rows:
        sb = f[("before", a.k, 2)] / f[("before", a.k, 1)] / 2 * 100
        sa = f[("after", a.k, 2)] / f[("after", a.k, 1)] / 2 * 100
        vtk_text = f"{vtk_fps:.2f} | {f[('after', a.k, 2)] / vtk_fps:.2f}" if vtk_fps else "- | -"
        print(f"| {name} {'×'.join(map(str, dims))} | {a.size}² | {f[('before', a.k, 2)]:.2f} / "
              f"{f[('after', a.k, 2)]:.2f} | {f[('after', a.k, 2)] / f[('before', a.k, 2)]:.2f} | "
              f"{f[('before', 0, 2)]:.2f} / {f[('after', 0, 2)]:.2f} | {f[('before', a.k, 1)]:.2f} / "
              f"{f[('after', a.k, 1)]:.2f} | {sb:.0f} % / {sa:.0f} % | {vtk_text} | "
              f"{f[('before', a.k, 2, 'cp')] / 1e6:.1f} / {f[('after', a.k, 2, 'cp')] / 1e6:.1f} | {difference} |")


if __name__ == "__main__":
    main()
