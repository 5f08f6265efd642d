#!/usr/bin/env python3
"""DVR benchmark (dissertation Tables 6.2-6.4): voxstore render --mode dvr with k = 0 (BONO ray
marching) and the hybrid lists on shared data volumes and rmi, over the views of §6.2 (phi in
{15, 45, 75}, theta in {12, 102}), at each image size; and VTK's vtkFixedPointVolumeRayCastMapper
on the same volume, image size, camera, step and the matching 1D transfer function, in the same run.

For each volume and size: a k sweep (--ks, one warm frame per view and k), the best k (highest fps in
the sweep), then k = 0 and the best k again, --repeats warm frames per view each (median per view),
and VTK (--repeats frames per view after one untimed frame). Ours and VTK's are both warm frames: the
data in memory (`voxstore render --repeat`: the first frame pages the blocks in and is not timed;
--cache-budget 8G holds every block of these volumes).
Every volume is ingested once into a store in a scratch directory.

Usage: bench/dvr_bench.py BUILD_DIR [--data DIR] [--sizes 512,1024] [--threads 2] [--views 6]
                          [--ks 20,40,55,80] [--repeats 3] [--volumes engine,bonsai,...] [--no-vtk]
VTK runs under /usr/bin/python3 (Debian python3-vtk9); its render window needs an X server, so the
script runs it under `xvfb-run -a` when DISPLAY is unset (package xvfb). Prints one JSON line per
measured pair ({"name", "baseline", "ours", "unit", "ratio"}) and the Markdown tables.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

# (name, file under --data or "synth:KIND:X,Y,Z:TIMESTEP", type, 1D transfer function [v, r, g, b, opacity per
# voxel], step Δt)
BONE = [[0, 0, 0, 0, 0], [1150, 0.9, 0.8, 0.65, 0], [1400, 0.95, 0.9, 0.8, 0.25], [2200, 1, 1, 0.95, 0.6],
        [4095, 1, 1, 1, 0.8], [4096, 0, 0, 0, 0]]  # the last point hides ctbunny's padding (63536)
VOLUMES = [
    ("engine", "engine/engine_256x256x128_uint8.raw.zst", "uint8",
     [[0, 0, 0, 0, 0], [90, 0.6, 0.6, 0.7, 0], [140, 0.7, 0.7, 0.8, 0.05], [200, 1, 0.8, 0.5, 0.4], [255, 1, 1, 1, 0.8]],
     0.5),
    ("bonsai", "bonsai/bonsai_256x256x256_uint8.raw.zst", "uint8",
     [[0, 0, 0, 0, 0], [40, 0.3, 0.8, 0.25, 0], [60, 0.3, 0.8, 0.25, 0.06], [120, 0.75, 0.5, 0.3, 0.1],
      [255, 0.8, 0.6, 0.4, 0.8]], 0.5),
    ("vhf_head_ct", "vhf_head_ct/vhf_head_ct_512x512x234_uint16.raw.zst", "uint16", BONE, 0.5),
    ("vhm_hip_ct", "vhm_hip_ct/vhm_hip_ct_512x512x200_uint16.raw.zst", "uint16", BONE, 0.5),
    ("ctbunny", "ctbunny/ctbunny_512x512x361_uint16.raw.zst", "uint16", BONE, 0.5),
    ("chris_t1_mri", "chris_t1_mri/chris_t1_188x256x190_uint8.raw.zst", "uint8",
     [[0, 0, 0, 0, 0], [40, 0.8, 0.6, 0.5, 0], [80, 0.9, 0.7, 0.6, 0.03], [150, 1, 0.9, 0.8, 0.15], [255, 1, 1, 1, 0.4]],
     0.5),
    ("rmi", "synth:rmi:512,512,480:250", "uint8",
     [[0, 0, 0, 0, 0], [83, 1, 0.55, 0.15, 0], [128, 1, 0.55, 0.15, 0.35], [173, 1, 0.55, 0.15, 0], [200, 0.2, 0.4, 1, 0],
      [201, 0.2, 0.4, 1, 0.004], [255, 0.2, 0.4, 1, 0.004]], 0.5),
    # A volume no preset was tuned on, where most samples are composited: the mixing layer in mid-run
    # (dense, turbulent) under a semi-transparent band function over the whole value range, at Δt = 1.
    ("turbulent", "synth:rmi:512,512,512:135", "uint8",
     [[0, 0.1, 0.2, 0.6, 0.04], [64, 0.2, 0.5, 0.9, 0.08], [128, 1, 0.6, 0.2, 0.16], [192, 0.9, 0.9, 0.5, 0.08],
      [255, 1, 1, 1, 0.04]], 1.0),
]
VIEWS = [(15, 12), (45, 12), (75, 12), (15, 102), (45, 102), (75, 102)]


def voxstore_render(binary, store, tf, step, size, k, threads, phi, theta, out, frames):
    cmd = [binary, "render", "--store", store, "--timestep", "0", "--mode", "dvr", "--tf", tf, "--step", str(step),
           "--view", "far",
           "--phi", str(phi), "--theta", str(theta), "--size", f"{size}x{size}", "--k", str(k), "--threads",
           str(threads), "--out", out, "--json", "--repeat", str(frames), "--cache-budget", "8G"]
    res = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


VTK_CODE = r'''
import json, math, sys, time
import vtk
raw, dims, type_name, points, step, size, threads, views, repeats = json.loads(sys.argv[1])
reader = vtk.vtkImageReader2(); reader.SetFileName(raw)
if type_name == "uint8":
    reader.SetDataScalarTypeToUnsignedChar()
else:
    reader.SetDataScalarTypeToUnsignedShort()
reader.SetNumberOfScalarComponents(1); reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
reader.SetDataByteOrderToLittleEndian(); reader.SetFileDimensionality(3)
reader.FileLowerLeftOn()   # x fastest, then y, then z, no flip (the default flips y)
reader.Update()
color = vtk.vtkColorTransferFunction(); opacity = vtk.vtkPiecewiseFunction()
for v, r, g, b, o in points:
    color.AddRGBPoint(v, r, g, b)
    opacity.AddPoint(v, 1 - math.exp(-o))   # alpha per unit distance = 1 - exp(-extinction)
prop = vtk.vtkVolumeProperty(); prop.SetColor(color); prop.SetScalarOpacity(opacity)
prop.SetInterpolationTypeToLinear(); prop.ShadeOff(); prop.SetScalarOpacityUnitDistance(1.0)
mapper = vtk.vtkFixedPointVolumeRayCastMapper(); mapper.SetInputConnection(reader.GetOutputPort())
mapper.SetSampleDistance(step); mapper.SetAutoAdjustSampleDistances(0); mapper.SetNumberOfThreads(threads)
vol = vtk.vtkVolume(); vol.SetMapper(mapper); vol.SetProperty(prop)
ren = vtk.vtkRenderer(); ren.AddVolume(vol)
win = vtk.vtkRenderWindow(); win.SetOffScreenRendering(1); win.AddRenderer(ren); win.SetSize(size, size)
c = [(d - 1) / 2 for d in dims]; r = math.sqrt(sum(x * x for x in c))
dist = r / math.sin(math.radians(15))   # render/camera.cc MakeViewCamera, far view, square image
cam = ren.GetActiveCamera(); cam.SetFocalPoint(*c); cam.SetViewAngle(30)
out = []
for phi, theta in views:
    p, t = math.radians(phi), math.radians(theta)
    cam.SetPosition(c[0] + dist * math.sin(p) * math.cos(t), c[1] + dist * math.sin(p) * math.sin(t),
                    c[2] + dist * math.cos(p))
    cam.SetViewUp(0, 0, 1); ren.ResetCameraClippingRange()
    win.Render()   # untimed: builds the mapper's tables for the first view
    times = []
    for _ in range(repeats):
        start = time.perf_counter(); win.Render(); times.append(time.perf_counter() - start)
    out.append(sorted(times)[len(times) // 2])
print(json.dumps(out))
'''


def vtk_seconds(raw, dims, type_name, points, step, size, threads, views, repeats):
    """Median seconds per frame of vtkFixedPointVolumeRayCastMapper for each view, or None."""
    cmd = ["/usr/bin/python3", "-c", VTK_CODE,
           json.dumps([raw, dims, type_name, points, step, size, threads, views, repeats])]
    if not os.environ.get("DISPLAY") and shutil.which("xvfb-run"):
        cmd = ["xvfb-run", "-a", "-s", f"-screen 0 {size + 64}x{size + 64}x24"] + cmd
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        lines = res.stderr.strip().splitlines() or ["no output"]
        print(f"vtk: skipped ({lines[-1]})", file=sys.stderr)
        return None
    return json.loads(res.stdout.strip().splitlines()[-1])


def prepare(binary, data, tmp, name, rel):
    """Returns (raw path for VTK, dims, store directory) for one volume."""
    store = os.path.join(tmp, name + ".store")
    raw = os.path.join(tmp, name + ".raw")
    if rel.startswith("synth:"):
        _, kind, dims_text, timestep = rel.split(":")
        subprocess.run([binary, "synth", "--kind", kind, "--dims", dims_text, "--timestep", timestep, "--out", raw],
                       check=True, capture_output=True)
        dims = [int(x) for x in dims_text.split(",")]
        source = [os.path.join(tmp, name + ".nhdr")]
    else:
        path = os.path.join(data, rel)
        if not os.path.exists(path):
            return None
        with open(raw, "wb") as f:
            subprocess.run(["zstd", "-dc", path], stdout=f, check=True)
        dims = [int(x) for x in rel.split("_")[-2].split("x")]
        source = [path]
    subprocess.run([binary, "ingest", "--input"] + source + ["--store", store, "--json"], check=True,
                   capture_output=True)
    return raw, dims, store


def prepared_volumes(binary, data, tmp, wanted):
    """Yields (name, type_name, raw, dims, store, tf path, points, step) for each volume of VOLUMES named in
    `wanted` that exists, ingested into a store under `tmp`, with its 1D transfer function written beside it."""
    for name, rel, type_name, points, step in (v for v in VOLUMES if v[0] in wanted):
        prepared = prepare(binary, data, tmp, name, rel)
        if prepared is None:
            print(f"{name}: {rel} missing under {data}, skipped", file=sys.stderr)
            continue
        raw, dims, store = prepared
        tf = os.path.join(tmp, name + ".tf.json")
        with open(tf, "w") as f:
            json.dump({"type": "1d", "points": points}, f)
        yield name, type_name, raw, dims, store, tf, points, step


def measure(binary, store, tf, step, size, k, threads, views, repeats, out):
    """Per view: the median seconds of `repeats` warm frames (one process renders an untimed first
    frame, which pages the blocks in, then the timed ones), and the statistics of the last frame."""
    seconds, stats = [], []
    for phi, theta in views:
        r = voxstore_render(binary, store, tf, step, size, k, threads, phi, theta, out, 1 + repeats)
        seconds.append(statistics.median(r["frame_seconds"][1:]))
        stats.append(r)
    return seconds, stats


def total(stats, key):
    return sum(s[key] for s in stats)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data"))
    ap.add_argument("--sizes", default="512,1024")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--views", type=int, default=6)
    ap.add_argument("--ks", default="20,40,55,80")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--volumes", default=",".join(v[0] for v in VOLUMES))
    ap.add_argument("--no-vtk", action="store_true")
    args = ap.parse_args()
    binary = os.path.join(args.build, "tools", "voxstore")
    views = VIEWS[:args.views]
    ks = [int(k) for k in args.ks.split(",")]
    wanted = args.volumes.split(",")
    rows, sweeps = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "o.png")
        for name, type_name, raw, dims, store, tf, points, step in prepared_volumes(binary, args.data, tmp, wanted):
            for size in (int(s) for s in args.sizes.split(",")):
                sweep = {k: sum(measure(binary, store, tf, step, size, k, args.threads, views, 1, out)[0]) for k in ks}
                best = min(ks, key=lambda k: sweep[k])
                sweeps.append((name, size, sweep))
                t0, s0 = measure(binary, store, tf, step, size, 0, args.threads, views, args.repeats, out)
                t1, s1 = measure(binary, store, tf, step, size, best, args.threads, views, args.repeats, out)
                vtk = None if args.no_vtk else vtk_seconds(raw, dims, type_name, points, step, size, args.threads,
                                                             views, args.repeats)
                n = len(views)
                esl = lambda s: total(s, "composition_steps") / max(1, total(s, "composition_steps") +
                                                                      total(s, "traversal_steps"))
                row = {"volume": f"{name} {'×'.join(map(str, dims))}", "size": size, "k": best, "threads": args.threads,
                       "fps_k0": n / sum(t0), "fps_ours": n / sum(t1), "fps_vtk": n / sum(vtk) if vtk else None,
                       "phase1_s": sum(s["seconds"]["phase1"] for s in s1) / n,
                       "phase2_s": sum(s["seconds"]["phase2"] for s in s1) / n,
                       "cp_k0": total(s0, "composition_steps") / n, "cp_ours": total(s1, "composition_steps") / n,
                       "cp_beyond_k": total(s1, "composition_steps_beyond_k") / n,
                       "trav_k0": total(s0, "traversal_steps") / n, "trav_ours": total(s1, "traversal_steps") / n,
                       "esl_k0": esl(s0), "esl_ours": esl(s1),
                       # composited samples per second of one thread's share of the frame
                       "cp_rate": total(s1, "composition_steps") / sum(t1) / args.threads}
                rows.append(row)
                label = f"dvr {name} {size}^2 fps"
                print(json.dumps({"name": f"{label} (k=0 vs k={best})", "baseline": row["fps_k0"],
                                  "ours": row["fps_ours"], "unit": "fps", "ratio": row["fps_ours"] / row["fps_k0"]}),
                      flush=True)
                if vtk:
                    print(json.dumps({"name": f"{label} (VTK fixed-point vs k={best})", "baseline": row["fps_vtk"],
                                      "ours": row["fps_ours"], "unit": "fps",
                                      "ratio": row["fps_ours"] / row["fps_vtk"]}), flush=True)
            os.unlink(raw)
            shutil.rmtree(store)
    print()
    print("| volume | size | k* | phase I s | phase II s | CP steps k=0 / k* (10^3) | beyond k (%) "
          "| traversal k=0 / k* (10^3) | ESL k=0 / k* (%) | fps k=0 | fps k* | k*/k=0 | fps VTK | k*/VTK "
          "| CP M/s per core |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        vtk_fps = f"{r['fps_vtk']:.2f}" if r["fps_vtk"] else "n/a"
        vtk_ratio = f"{r['fps_ours'] / r['fps_vtk']:.2f}" if r["fps_vtk"] else "n/a"
        print(f"| {r['volume']} | {r['size']}² | {r['k']} | {r['phase1_s']:.3f} | {r['phase2_s']:.3f} "
              f"| {r['cp_k0'] / 1e3:.0f} / {r['cp_ours'] / 1e3:.0f} "
              f"| {100 * r['cp_beyond_k'] / max(1, r['cp_ours']):.2f} | {r['trav_k0'] / 1e3:.0f} / "
              f"{r['trav_ours'] / 1e3:.0f} | {100 * r['esl_k0']:.1f} / {100 * r['esl_ours']:.1f} "
              f"| {r['fps_k0']:.2f} | {r['fps_ours']:.2f} | {r['fps_ours'] / r['fps_k0']:.2f} | {vtk_fps} | {vtk_ratio} "
              f"| {r['cp_rate'] / 1e6:.1f} |")
    print()
    print("k sweep (seconds for all views, one frame each):")
    print("| volume | size | " + " | ".join(f"k={k}" for k in ks) + " |")
    print("|---|---|" + "---|" * len(ks))
    for name, size, sweep in sweeps:
        print(f"| {name} | {size}² | " + " | ".join(f"{sweep[k]:.3f}" for k in ks) + " |")


if __name__ == "__main__":
    main()
