#!/usr/bin/env python3
"""A 4-D NIfTI series ingested in one command (`voxstore ingest --input X --timesteps 0:T-1`), from the
same volumes written by nibabel as `.nii` and as `.nii.gz`, by two builds side by side (alternating,
warm input: the files are read once before timing). Shows what a series of a compressed file costs
per step against the uncompressed one: before the kept decoder (storage/sources/data_stream.h),
step t of a `.nii.gz` decoded the t volumes before it again.
usage: series_ingest_bench.py OLD_VOXSTORE NEW_VOXSTORE [--dims 128] [--volumes 4,8,16] [--repeats 3]
Prints a Markdown table: seconds (median), MB/s of input (the raw volumes' bytes), and new / old.
"""
import argparse
import os
import shutil
import statistics
import subprocess
import tempfile
import time

import nibabel as nib
import numpy as np


def series(n, volumes):
    """A smooth blob drifting across the grid, uint8, [x, y, z, t] as NIfTI stores it."""
    x, y, z = np.meshgrid(*(np.linspace(-1, 1, n, dtype=np.float32),) * 3, indexing="ij")
    out = np.empty((n, n, n, volumes), dtype=np.uint8)
    for t in range(volumes):
        c = -0.5 + t / max(1, volumes - 1)
        out[..., t] = (255 * np.exp(-((x - c) ** 2 + y**2 + (z + c) ** 2) * 3)).astype(np.uint8)
    return out


def ingest_seconds(binary, path, volumes, scratch):
    store = os.path.join(scratch, "store")
    shutil.rmtree(store, ignore_errors=True)
    start = time.perf_counter()
    subprocess.run([binary, "ingest", "--input", path, "--store", store, "--timesteps", f"0:{volumes - 1}"],
                   check=True, capture_output=True)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--dims", type=int, default=128)
    parser.add_argument("--volumes", default="4,8,16")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    scratch = tempfile.mkdtemp(prefix="series-bench-")
    try:
        print("| volumes | input | old s | new s | new MB/s | new / old |")
        print("|---|---|---|---|---|---|")
        for volumes in (int(v) for v in args.volumes.split(",")):
            data = series(args.dims, volumes)
            for suffix in (".nii", ".nii.gz"):
                path = os.path.join(scratch, f"series{suffix}")
                nib.save(nib.Nifti1Image(data, np.eye(4)), path)
                with open(path, "rb") as f:  # warm: the input is in the page cache
                    while f.read(1 << 24):
                        pass
                times = {"old": [], "new": []}
                for _ in range(args.repeats):
                    for which in ("old", "new"):
                        times[which].append(ingest_seconds(getattr(args, which), path, volumes, scratch))
                old, new = statistics.median(times["old"]), statistics.median(times["new"])
                print(f"| {volumes} | `{suffix}` | {old:.2f} | {new:.2f} | {data.nbytes / new / 1e6:.0f} | {new / old:.2f} |",
                      flush=True)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
