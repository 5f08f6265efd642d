#!/usr/bin/env python3
"""DVR benchmark (dissertation Tables 6.2-6.4 style): voxstore render --mode dvr with k = 0 (BONO
ray marching) and the hybrid lists (k = 55) on shared data volumes, over the views of §6.2
(phi in {15, 45, 75}, theta in {12, 102}); and VTK's vtkFixedPointVolumeRayCastMapper (offscreen)
on the same volume and image size with the matching 1D transfer function.

Usage: bench/dvr_bench.py BUILD_DIR [--data DIR] [--size 512] [--threads N] [--views 6]
Needs /usr/bin/python3 with vtk for the VTK column (skipped otherwise). Prints one JSON line per
measured pair ({"name", "baseline", "ours", "unit", "ratio"}) and a Markdown table.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

# (name, file, 1D transfer function points [v, r, g, b, opacity per voxel])
VOLUMES = [
    ("engine", "engine/engine_256x256x128_uint8.raw.zst",
     [[0, 0, 0, 0, 0], [90, 0.6, 0.6, 0.7, 0], [140, 0.7, 0.7, 0.8, 0.05], [200, 1, 0.8, 0.5, 0.4], [255, 1, 1, 1, 0.8]]),
    ("bonsai", "bonsai/bonsai_256x256x256_uint8.raw.zst",
     [[0, 0, 0, 0, 0], [40, 0.3, 0.8, 0.25, 0], [60, 0.3, 0.8, 0.25, 0.06], [120, 0.75, 0.5, 0.3, 0.1],
      [255, 0.8, 0.6, 0.4, 0.8]]),
]
VIEWS = [(15, 12), (45, 12), (75, 12), (15, 102), (45, 102), (75, 102)]

def run_voxstore(binary, volume, tf, size, k, threads, phi, theta, out):
    cmd = [binary, "render", "--input", volume, "--mode", "dvr", "--tf", tf, "--view", "far", "--phi", str(phi),
           "--theta", str(theta), "--size", f"{size}x{size}", "--k", str(k), "--threads", str(threads), "--out", out,
           "--json"]
    res = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def vtk_time(raw_zst, dims, points, size, phi, theta, repeats=3):
    """Seconds per frame of vtkFixedPointVolumeRayCastMapper, run under /usr/bin/python3."""
    code = r'''
import json, math, os, subprocess, sys, tempfile, time
import vtk
path, dims, points, size, phi, theta, repeats = json.loads(sys.argv[1])
raw = tempfile.NamedTemporaryFile(suffix=".raw", delete=False)
raw.write(subprocess.run(["zstd", "-dc", path], capture_output=True, check=True).stdout); raw.close()
reader = vtk.vtkImageReader2(); reader.SetFileName(raw.name); reader.SetDataScalarTypeToUnsignedChar()
reader.SetNumberOfScalarComponents(1); reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
reader.SetDataByteOrderToLittleEndian(); reader.SetFileDimensionality(3); reader.Update()
img = reader.GetOutput(); os.unlink(raw.name)
color = vtk.vtkColorTransferFunction(); opacity = vtk.vtkPiecewiseFunction()
for v, r, g, b, o in points:
    color.AddRGBPoint(v, r, g, b)
    opacity.AddPoint(v, 1 - math.exp(-o))   # alpha per unit distance = 1 - exp(-extinction)
prop = vtk.vtkVolumeProperty(); prop.SetColor(color); prop.SetScalarOpacity(opacity)
prop.SetInterpolationTypeToLinear(); prop.ShadeOff(); prop.SetScalarOpacityUnitDistance(1.0)
mapper = vtk.vtkFixedPointVolumeRayCastMapper(); mapper.SetInputData(img)
mapper.SetSampleDistance(0.5); mapper.SetAutoAdjustSampleDistances(0)
vol = vtk.vtkVolume(); vol.SetMapper(mapper); vol.SetProperty(prop)
ren = vtk.vtkRenderer(); ren.AddVolume(vol)
win = vtk.vtkRenderWindow(); win.SetOffScreenRendering(1); win.AddRenderer(ren); win.SetSize(size, size)
c = [(d - 1) / 2 for d in dims]; r = 0.5 * math.sqrt(sum((d - 1) ** 2 for d in dims))
dist = r / math.sin(math.radians(15))
p, t = math.radians(phi), math.radians(theta)
cam = ren.GetActiveCamera(); cam.SetFocalPoint(*c); cam.SetViewAngle(30)
cam.SetPosition(c[0] + dist * math.sin(p) * math.cos(t), c[1] + dist * math.sin(p) * math.sin(t), c[2] + dist * math.cos(p))
cam.SetViewUp(0, 0, 1); ren.ResetCameraClippingRange()
win.Render()
start = time.perf_counter()
for _ in range(repeats):
    mapper.Modified(); win.Render()
print((time.perf_counter() - start) / repeats)
'''
    args = json.dumps([raw_zst, dims, points, size, phi, theta, repeats])
    res = subprocess.run(["/usr/bin/python3", "-c", code, args], capture_output=True, text=True)
    if res.returncode != 0:
        print("vtk: skipped (" + res.stderr.strip().splitlines()[-1] + ")", file=sys.stderr)
        return None
    return float(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data"))
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--views", type=int, default=6)
    ap.add_argument("--k", type=int, default=55)
    args = ap.parse_args()
    binary = os.path.join(args.build, "tools", "voxstore")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, rel, points in VOLUMES:
            path = os.path.join(args.data, rel)
            if not os.path.exists(path):
                print(f"{name}: {path} missing, skipped", file=sys.stderr)
                continue
            tf = os.path.join(tmp, name + ".json")
            with open(tf, "w") as f:
                json.dump({"type": "1d", "points": points}, f)
            dims = [int(x) for x in rel.split("_")[-2].split("x")]
            acc = {k: {"seconds": 0.0, "cp": 0, "trav": 0, "beyond": 0, "p1": 0.0, "p2": 0.0} for k in (0, args.k)}
            vtk_total, vtk_views = 0.0, 0
            for phi, theta in VIEWS[:args.views]:
                for k in (0, args.k):
                    j = run_voxstore(binary, path, tf, args.size, k, args.threads, phi, theta, os.path.join(tmp, "o.png"))
                    a = acc[k]
                    a["seconds"] += j["seconds"]["total"]
                    a["p1"] += j["seconds"]["phase1"]
                    a["p2"] += j["seconds"]["phase2"]
                    a["cp"] += j["composition_steps"]
                    a["trav"] += j["traversal_steps"]
                    a["beyond"] += j["composition_steps_beyond_k"]
                    threads = j["threads"]
                t = vtk_time(path, dims, points, args.size, phi, theta)
                if t is not None:
                    vtk_total += t
                    vtk_views += 1
            n = min(args.views, len(VIEWS))
            base, ours = acc[0], acc[args.k]
            esl = lambda a: a["cp"] / max(1, a["cp"] + a["trav"])
            row = {"volume": name, "views": n, "threads": threads, "k": args.k,
                   "fps_k0": n / base["seconds"], "fps_ours": n / ours["seconds"],
                   "phase1_s": ours["p1"] / n, "phase2_s": ours["p2"] / n,
                   "cp_steps": ours["cp"] / n, "cp_beyond_k": ours["beyond"] / n,
                   "trav_k0": base["trav"] / n, "trav_ours": ours["trav"] / n,
                   "esl_k0": esl(base), "esl_ours": esl(ours),
                   "fps_vtk": vtk_views / vtk_total if vtk_views else None}
            rows.append(row)
            print(json.dumps({"name": f"dvr {name} {args.size}^2 fps (k=0 vs k={args.k})", "baseline": row["fps_k0"],
                              "ours": row["fps_ours"], "unit": "fps", "ratio": row["fps_ours"] / row["fps_k0"]}))
            if row["fps_vtk"]:
                print(json.dumps({"name": f"dvr {name} {args.size}^2 fps (VTK fixed-point vs k={args.k})",
                                  "baseline": row["fps_vtk"], "ours": row["fps_ours"], "unit": "fps",
                                  "ratio": row["fps_ours"] / row["fps_vtk"]}))
    print()
    print(f"| volume | k | phase I s | phase II s | CP steps (10^3) | beyond k (%) | traversal k=0 / k* (10^3) "
          f"| ESL k=0 / k* (%) | fps k=0 | fps k* | ratio | fps VTK |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        vtk_fps = f"{r['fps_vtk']:.2f}" if r["fps_vtk"] else "n/a"
        print(f"| {r['volume']} | {r['k']} | {r['phase1_s']:.3f} | {r['phase2_s']:.3f} | {r['cp_steps'] / 1e3:.0f} "
              f"| {100 * r['cp_beyond_k'] / max(1, r['cp_steps']):.2f} | {r['trav_k0'] / 1e3:.0f} / "
              f"{r['trav_ours'] / 1e3:.0f} | {100 * r['esl_k0']:.1f} / {100 * r['esl_ours']:.1f} "
              f"| {r['fps_k0']:.2f} | {r['fps_ours']:.2f} | {r['fps_ours'] / r['fps_k0']:.2f} | {vtk_fps} |")


if __name__ == "__main__":
    main()
