#!/usr/bin/python3
"""voxstore query vs vtkFlyingEdges3D: triangles per second on the same in-memory volume.

Results in bench/RESULTS.md, "## query (Tables 4.4, 4.5, goals)". Run it with /usr/bin/python3
(Debian's python3-vtk9):

  query_vs_vtk.py BUILD_DIR DATA_DIR [--scratch PARENT] [--repeats 5] [--threads 2] [--only NAME]

(--only: just the volumes whose name contains NAME, e.g. `--only vhm_hip_ct` for goal (c).)

Volumes: 512^3 and 1024^3 uint8 rmi (step 250 of 270, written by `voxstore synth`; every isovalue
of it is dense) and two real CTs of DATA_DIR: vhm_hip_ct at a dense and two sparse isovalues, ctbunny dense. Files go to a fresh directory
under PARENT (default $TMPDIR or /tmp), deleted at the end.

  vtkFlyingEdges3D: the volume is read into a vtkImageData once; the timed part is Update() alone
    (normals, gradients, scalars off), with vtkSMPTools.Initialize(threads) on its default backend.
  voxstore: `voxstore query --io mmap --count-only --threads N --json` on a store of the same volume
    after one untimed query that brings the brick file into the page cache (warm);
    the time is the query's own seconds.total (index lookup, retrieval, triangulation, merging;
    the store already open, as FE's volume is already in memory). The last column, "process s", is
    the whole `voxstore query` process as a user waits for it (start-up, opening the store and its
    index, the query, exit), for reference.

Every figure is the median of --repeats runs; FE's and voxstore's runs alternate, so machine load
hits both alike. The script checks that both give the same triangle and vertex counts (exit 1 if
not). "active %" is active metacells over all metacells of the grid (FE visits every cell).
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import vtk

SCALAR_TYPES = {"uint8": vtk.VTK_UNSIGNED_CHAR, "uint16": vtk.VTK_UNSIGNED_SHORT}

# (name, dataset folder or None for synth, dims, type, [(label, isovalue), ...])
VOLUMES = [
    ("rmi 512^3 t=250", None, (512, 512, 512), "uint8", [("dense", 70), ("dense", 200)]),
    ("rmi 1024^3 t=250", None, (1024, 1024, 1024), "uint8", [("dense", 70)]),
    ("vhm_hip_ct", "vhm_hip_ct", (512, 512, 200), "uint16", [("dense", 1000), ("sparse", 1500), ("sparse", 2000)]),
    # ctbunny's out-of-view padding (63536) puts >= 5.8 % of its metacells on every isosurface.
    ("ctbunny", "ctbunny", (512, 512, 361), "uint16", [("dense", 500)]),
]


def read_image(path, dims, scalar_type):
    reader = vtk.vtkImageReader()
    reader.SetFileName(path)
    reader.SetDataScalarType(SCALAR_TYPES[scalar_type])
    reader.SetDataByteOrderToLittleEndian()
    reader.SetFileDimensionality(3)
    reader.SetFileLowerLeft(True)  # rows in file order, as voxstore reads them
    reader.SetNumberOfScalarComponents(1)
    reader.SetHeaderSize(0)
    reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
    reader.Update()
    image = vtk.vtkImageData()
    image.DeepCopy(reader.GetOutput())
    return image


def flying_edges(image, iso):
    fe = vtk.vtkFlyingEdges3D()
    fe.SetInputData(image)
    fe.SetValue(0, iso)
    fe.ComputeNormalsOff()
    fe.ComputeGradientsOff()
    fe.ComputeScalarsOff()
    start = time.perf_counter()
    fe.Update()
    seconds = time.perf_counter() - start
    out = fe.GetOutput()
    return seconds, out.GetNumberOfPolys(), out.GetNumberOfPoints()


def voxstore_query(voxstore, store, iso, threads):
    """The query's JSON statistics, with the process's wall-clock seconds added as "process"."""
    start = time.perf_counter()
    out = subprocess.run([voxstore, "query", "--store", store, "--iso", str(iso), "--io", "mmap",
                          "--count-only", "--threads", str(threads), "--json"],
                         check=True, capture_output=True, text=True).stdout
    stats = json.loads(out.splitlines()[0])
    stats["process"] = time.perf_counter() - start
    return stats


def grid_metacells(dims, m):
    count = 1
    for d in dims:
        count *= (d - 2) // m + 1
    return count


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("data")
    parser.add_argument("--scratch", default=os.environ.get("TMPDIR", "/tmp"))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--only", default="", help="run only the volumes whose name contains this")
    args = parser.parse_args()
    voxstore = os.path.join(args.build, "tools", "voxstore")
    scratch = tempfile.mkdtemp(prefix="voxstore-vs-vtk.", dir=args.scratch)

    vtk.vtkSMPTools.Initialize(args.threads)
    print(f"machine: {os.cpu_count()} cores; {time.strftime('%Y-%m-%d', time.gmtime())}; "
          f"VTK {vtk.vtkVersion.GetVTKVersion()}, SMP backend {vtk.vtkSMPTools.GetBackend()}, "
          f"{vtk.vtkSMPTools.GetEstimatedNumberOfThreads()} threads; voxstore --threads {args.threads}; "
          f"medians of {args.repeats}")
    print()
    print("| volume | iso | kind | active MC | active % of grid | triangles | vertices | FE s | voxstore s "
          "| FE Mtri/s | voxstore Mtri/s | voxstore / FE | process s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    mismatches = 0
    try:
        for name, folder, dims, scalar_type, isos in VOLUMES:
            if args.only not in name:
                continue
            raw = os.path.join(scratch, "volume.raw")
            if folder is None:
                subprocess.run([voxstore, "synth", "--kind", "rmi", "--dims", ",".join(map(str, dims)),
                                "--type", scalar_type, "--timestep", "250", "--out", raw],
                               check=True, capture_output=True)
            else:
                src = os.path.join(args.data, folder,
                                   f"{folder}_{dims[0]}x{dims[1]}x{dims[2]}_{scalar_type}.raw.zst")
                subprocess.run(["zstd", "-q", "-d", "-f", src, "-o", raw], check=True)
            store = os.path.join(scratch, "store")
            subprocess.run([voxstore, "ingest", "--input", raw, "--dims", ",".join(map(str, dims)),
                            "--type", scalar_type, "--store", store],
                           check=True, capture_output=True)
            image = read_image(raw, dims, scalar_type)
            os.remove(raw)
            grid = grid_metacells(dims, 8)
            for label, iso in isos:
                voxstore_query(voxstore, store, iso, args.threads)  # warm the page cache
                fe_s, ours_s, process_s, fe_counts, ours = [], [], [], None, None
                for _ in range(args.repeats):
                    seconds, tris, verts = flying_edges(image, iso)
                    fe_s.append(seconds)
                    fe_counts = (tris, verts)
                    ours = voxstore_query(voxstore, store, iso, args.threads)
                    ours_s.append(ours["seconds"]["total"])
                    process_s.append(ours["process"])
                fe_med, ours_med = statistics.median(fe_s), statistics.median(ours_s)
                same = fe_counts == (ours["triangles"], ours["vertices"])
                mismatches += not same
                counts = (f"{ours['triangles']} | {ours['vertices']}" if same else
                          f"MISMATCH FE {fe_counts[0]} / ours {ours['triangles']} | "
                          f"FE {fe_counts[1]} / ours {ours['vertices']}")
                print(f"| {name} | {iso} | {label} | {ours['active_metacells']} | "
                      f"{100 * ours['active_metacells'] / grid:.2f} | {counts} | {fe_med:.3f} | {ours_med:.3f} | "
                      f"{fe_counts[0] / fe_med / 1e6:.2f} | {ours['triangles'] / ours_med / 1e6:.2f} | "
                      f"{fe_med / ours_med:.2f} | {statistics.median(process_s):.3f} |", flush=True)
            del image
            shutil.rmtree(store)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
