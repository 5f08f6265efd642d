"""Writes a NIfTI file with nibabel, the independent writer of nifti_source_test.

usage: write_nifti.py RAW OUT --dims X,Y,Z[,T] --dtype uint8|int16|uint16|float32|float64
                      [--version 1|2] [--zooms DX,DY,DZ] [--slope S --inter I] [--big-endian]
                      [--expected FILE]

RAW holds little-endian samples of --dtype, x fastest, then y, z, t. OUT's extension picks the
form: .nii, .nii.gz, or .hdr (a .hdr/.img pair). --expected re-reads OUT with nibabel and writes
the values nibabel reports (scaling applied) as little-endian float32, x fastest.
"""
import argparse
import sys

import numpy as np

try:
    import nibabel as nib
except ImportError:
    sys.exit("write_nifti.py: python3-nibabel is not installed")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("raw")
    p.add_argument("out")
    p.add_argument("--dims", required=True)
    p.add_argument("--dtype", required=True)
    p.add_argument("--version", type=int, default=1)
    p.add_argument("--zooms")
    p.add_argument("--slope", type=float)
    p.add_argument("--inter", type=float, default=0.0)
    p.add_argument("--big-endian", action="store_true")
    p.add_argument("--expected")
    a = p.parse_args()

    dims = [int(v) for v in a.dims.split(",")]
    data = np.fromfile(a.raw, dtype=np.dtype(a.dtype).newbyteorder("<"))
    data = data.reshape(dims[::-1]).transpose()  # x fastest in the file = Fortran order here
    pair = a.out.endswith(".hdr")
    image_class = {(1, False): nib.Nifti1Image, (1, True): nib.Nifti1Pair,
                   (2, False): nib.Nifti2Image, (2, True): nib.Nifti2Pair}[(a.version, pair)]
    header = image_class.header_class(endianness=">" if a.big_endian else "<")
    header.set_data_dtype(np.dtype(a.dtype))
    image = image_class(data, np.eye(4), header=header)
    if a.zooms:
        zooms = [float(v) for v in a.zooms.split(",")]
        image.header.set_zooms(tuple(zooms + [1.0] * (len(dims) - 3)))
    if a.slope is not None:
        image.header.set_slope_inter(a.slope, a.inter)
    nib.save(image, a.out)

    if a.expected:
        back = np.asarray(nib.load(a.out).dataobj)
        back.astype("<f4").ravel(order="F").tofile(a.expected)


if __name__ == "__main__":
    main()
