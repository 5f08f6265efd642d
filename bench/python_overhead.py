#!/usr/bin/env python3
"""The voxstore Python module's overhead on queries and frames, against the library's in-process time.

Usage: PYTHONPATH=BUILD/python python3 bench/python_overhead.py BUILD/tools/voxstore [--dims N] [--repeats R]
Makes a white-noise uint8 volume of N³ voxels with voxstore.synth (a dense isosurface: N = 256
gives about 10 M triangles at λ = 128), ingests it into a temporary store, then alternates, R times
each, with the page cache warm (io=buffered on both sides):
  cli count   `voxstore query --count-only --json`: its in-process seconds.total (the baseline)
  py count    store.count(): wall time of the Python call
  py query    store.query(): wall time, the mesh kept as numpy arrays, and the in-process total
              of the same call (mesh.stats), so wall − total is what the binding adds
  py render   voxstore.Renderer.render() of a 1024² DVR frame (preset rmi, far view) after a warm-up
              frame: wall time against the frame's in-process seconds.total (frame.stats)
Prints medians and the ratios to the baseline.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import voxstore


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binary")
    parser.add_argument("--dims", type=int, default=256)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--iso", type=float, default=128)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "noise.vox")
        store = voxstore.Store.create(path)
        store.ingest(voxstore.synth("noise", (args.dims,) * 3, "uint8"), timestep=0)
        cli, py_count, py_wall, py_inside = [], [], [], []
        for _ in range(args.repeats):
            done = subprocess.run([args.binary, "query", "--store", path, "--iso", str(args.iso), "--count-only",
                                   "--io", "buffered", "--json"], capture_output=True, text=True, check=True)
            cli.append(json.loads(done.stdout)["seconds"]["total"])
            start = time.perf_counter()
            counts = store.count(0, args.iso, io="buffered")[0]
            py_count.append(time.perf_counter() - start)
            start = time.perf_counter()
            mesh = store.query(0, args.iso, io="buffered")
            py_wall.append(time.perf_counter() - start)
            py_inside.append(mesh.stats["seconds"]["total"])
            del mesh
        base = statistics.median(cli)
        print(f"noise {args.dims}^3 uint8, iso {args.iso}: {counts['triangles']} triangles, "
              f"{counts['vertices']} vertices; medians of {args.repeats}, load {os.getloadavg()[0]:.1f}")
        for name, values in (("cli count (in-process)", cli), ("py count (wall)", py_count),
                             ("py query (wall)", py_wall), ("py query (in-process)", py_inside)):
            m = statistics.median(values)
            print(f"  {name:24s} {m * 1e3:9.1f} ms  {m / base:6.3f}x")
        overhead = statistics.median(w - i for w, i in zip(py_wall, py_inside))
        print(f"  py query wall - in-process: {overhead * 1e3:.1f} ms "
              f"({overhead / statistics.median(py_inside) * 100:.2f} % of the query)")
        renderer = voxstore.Renderer(store, 0)
        renderer.render(mode="dvr", tf="preset:rmi", size=(1024, 1024))
        frame_wall, frame_inside = [], []
        for _ in range(args.repeats):
            start = time.perf_counter()
            frame = renderer.render(mode="dvr", tf="preset:rmi", size=(1024, 1024))
            frame_wall.append(time.perf_counter() - start)
            frame_inside.append(frame.stats["seconds"]["total"])
        overhead = statistics.median(w - i for w, i in zip(frame_wall, frame_inside))
        print(f"  py render 1024^2 dvr (wall) {statistics.median(frame_wall) * 1e3:9.1f} ms, in-process "
              f"{statistics.median(frame_inside) * 1e3:.1f} ms: {overhead * 1e3:.1f} ms "
              f"({overhead / statistics.median(frame_inside) * 100:.2f} % of the frame)")


if __name__ == "__main__":
    main()
