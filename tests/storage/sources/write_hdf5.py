"""Writes an HDF5 file with h5py, the independent writer of hdf5_source_test.

usage: write_hdf5.py RAW OUT --shape D0,D1,...  --dtype uint8|int16|uint16|float32|float64|int32
                     --dataset /group/name [--chunks C0,C1,...] [--gzip] [--big-endian]
                     [--also /other/name]

RAW holds little-endian samples of --dtype in C order of --shape (last axis fastest). --also adds
a small second dataset, so that the file holds more than one.
"""
import argparse
import sys

import numpy as np

try:
    import h5py
except ImportError:
    sys.exit("write_hdf5.py: python3-h5py is not installed")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("raw")
    p.add_argument("out")
    p.add_argument("--shape", required=True)
    p.add_argument("--dtype", required=True)
    p.add_argument("--dataset", required=True)
    p.add_argument("--chunks")
    p.add_argument("--gzip", action="store_true")
    p.add_argument("--big-endian", action="store_true")
    p.add_argument("--also")
    a = p.parse_args()

    shape = tuple(int(v) for v in a.shape.split(","))
    data = np.fromfile(a.raw, dtype=np.dtype(a.dtype).newbyteorder("<")).reshape(shape)
    stored = np.dtype(a.dtype).newbyteorder(">" if a.big_endian else "<")
    options = {}
    if a.chunks:
        options["chunks"] = tuple(int(v) for v in a.chunks.split(","))
    if a.gzip:
        options["compression"] = "gzip"
        options["shuffle"] = True
    with h5py.File(a.out, "w") as f:
        f.create_dataset(a.dataset, data=data.astype(stored), dtype=stored, **options)
        if a.also:
            f.create_dataset(a.also, data=np.zeros((2, 3), dtype="<f8"))


if __name__ == "__main__":
    main()
