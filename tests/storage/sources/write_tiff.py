"""Writes a TIFF stack with tifffile, the independent writer of tiff_source_test.

usage: write_tiff.py RAW OUT --dims X,Y,Z --dtype uint8|int16|uint16|float32|float64|uint32
                     [--bigtiff] [--compression zlib|lzw|packbits] [--tile H,W] [--big-endian]
                     [--rgb] [--slices PATTERN --numbers N0,N1,...]

RAW holds little-endian samples of --dtype, x fastest, then y, z; OUT gets one page per z slice
(--rgb: one RGB page per z slice, each channel the same grey values). With --slices, OUT is a
directory and slice z is the one-page file OUT/(PATTERN % Nz).
"""
import argparse
import os
import sys

import numpy as np

try:
    import tifffile
except ImportError:
    sys.exit("write_tiff.py: python3-tifffile is not installed")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("raw")
    p.add_argument("out")
    p.add_argument("--dims", required=True)
    p.add_argument("--dtype", required=True)
    p.add_argument("--bigtiff", action="store_true")
    p.add_argument("--compression")
    p.add_argument("--tile")
    p.add_argument("--big-endian", action="store_true")
    p.add_argument("--rgb", action="store_true")
    p.add_argument("--slices")
    p.add_argument("--numbers")
    a = p.parse_args()

    x, y, z = (int(v) for v in a.dims.split(","))
    data = np.fromfile(a.raw, dtype=np.dtype(a.dtype).newbyteorder("<")).reshape(z, y, x)
    data = data.astype(np.dtype(a.dtype).newbyteorder(">" if a.big_endian else "<"))
    options = {"bigtiff": a.bigtiff, "byteorder": ">" if a.big_endian else "<"}
    if a.compression:
        options["compression"] = a.compression
    if a.tile:
        options["tile"] = tuple(int(v) for v in a.tile.split(","))
    if a.rgb:
        data = np.stack([data] * 3, axis=-1)
        options["photometric"] = "rgb"
    else:
        options["photometric"] = "minisblack"
    bigtiff, byteorder = options.pop("bigtiff"), options.pop("byteorder")
    if a.slices:
        numbers = [int(v) for v in a.numbers.split(",")]
        for n, page in zip(numbers, data, strict=True):
            with tifffile.TiffWriter(os.path.join(a.out, a.slices % n), bigtiff=bigtiff, byteorder=byteorder) as w:
                w.write(page, **options)
        return
    with tifffile.TiffWriter(a.out, bigtiff=bigtiff, byteorder=byteorder) as w:
        for page in data:  # one page per slice, whatever tifffile's default series layout
            w.write(page, contiguous=False, **options)


if __name__ == "__main__":
    main()
