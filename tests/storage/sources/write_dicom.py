"""Writes a DICOM series with pydicom, the independent writer of dicom_series_source_test.

usage: write_dicom.py RAW DIR --dims X,Y,Z --dtype uint8|uint16|int16 --series UID
                      [--spacing DX,DY,DZ] [--orientation R1,R2,R3,C1,C2,C3] [--slope S --inter I]
                      [--bits-stored N] [--prefix NAME] [--skip K] [--odd-size K] [--rle]
                      [--dicomdir]

RAW holds little-endian samples, x fastest, then y, z. Slice k goes to a file whose name comes from
a fixed shuffle (so name order is not z order), at ImagePositionPatient = k·DZ along the normal
row × column. --skip K leaves slice K out; --odd-size K writes slice K one column narrower. --rle
compresses the pixel data with pydicom's RLE Lossless encoder (a compressed transfer syntax).
--dicomdir writes DIR as a DICOM file-set instead: pydicom's FileSet lays the files out in
subfolders of its own and indexes them in DIR/DICOMDIR.
"""
import argparse
import os
import random
import shutil
import sys

import numpy as np

try:
    import pydicom
    from pydicom.dataset import FileDataset, FileMetaDataset
    from pydicom.fileset import FileSet
    from pydicom.uid import CTImageStorage, ExplicitVRLittleEndian, RLELossless, generate_uid
except ImportError:
    sys.exit("write_dicom.py: python3-pydicom is not installed")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("raw")
    p.add_argument("dir")
    p.add_argument("--dims", required=True)
    p.add_argument("--dtype", required=True)
    p.add_argument("--series", required=True)
    p.add_argument("--spacing", default="1,1,1")
    p.add_argument("--orientation", default="1,0,0,0,1,0")
    p.add_argument("--slope", type=float)
    p.add_argument("--inter", type=float, default=0.0)
    p.add_argument("--bits-stored", type=int)
    p.add_argument("--prefix", default="IM")
    p.add_argument("--skip", type=int, default=-1)
    p.add_argument("--odd-size", type=int, default=-1)
    p.add_argument("--rle", action="store_true")
    p.add_argument("--dicomdir", action="store_true")
    a = p.parse_args()

    x, y, z = (int(v) for v in a.dims.split(","))
    dx, dy, dz = (float(v) for v in a.spacing.split(","))
    o = np.array([float(v) for v in a.orientation.split(",")])
    normal = np.cross(o[:3], o[3:])
    dtype = np.dtype(a.dtype).newbyteorder("<")
    data = np.fromfile(a.raw, dtype=dtype).reshape(z, y, x)
    out_dir = a.dir + ".staged" if a.dicomdir else a.dir
    os.makedirs(out_dir, exist_ok=True)
    names = list(range(z))
    random.Random(7).shuffle(names)
    study = generate_uid()
    bits = dtype.itemsize * 8
    for k in range(z):
        if k == a.skip:
            continue
        pixels = data[k][:, :-1] if k == a.odd_size else data[k]
        meta = FileMetaDataset()
        meta.MediaStorageSOPClassUID = CTImageStorage
        meta.MediaStorageSOPInstanceUID = generate_uid()
        meta.TransferSyntaxUID = ExplicitVRLittleEndian
        path = os.path.join(out_dir, "%s%04d" % (a.prefix, names[k]))
        ds = FileDataset(path, {}, file_meta=meta, preamble=b"\0" * 128)
        ds.SOPClassUID = CTImageStorage
        ds.SOPInstanceUID = meta.MediaStorageSOPInstanceUID
        ds.StudyInstanceUID = study
        ds.SeriesInstanceUID = a.series
        ds.Modality = "CT"
        ds.PatientID = "voxstore-test"
        ds.PatientName = "Test^Volume"
        ds.StudyDate, ds.StudyTime, ds.StudyID = "20261224", "120000", "1"
        ds.SeriesNumber = 1
        ds.InstanceNumber = names[k] + 1  # deliberately not the slice order either
        ds.ImageOrientationPatient = [float(v) for v in o]
        ds.ImagePositionPatient = [float(v) for v in (10.0, -20.0, 5.0) + k * dz * normal]
        ds.PixelSpacing = [dy, dx]  # row spacing (between rows), column spacing
        ds.SliceThickness = dz
        ds.Rows, ds.Columns = pixels.shape
        ds.SamplesPerPixel = 1
        ds.PhotometricInterpretation = "MONOCHROME2"
        ds.BitsAllocated = bits
        ds.BitsStored = a.bits_stored or bits
        ds.HighBit = ds.BitsStored - 1
        ds.PixelRepresentation = 1 if dtype.kind == "i" else 0
        if a.slope is not None:
            ds.RescaleSlope = a.slope
            ds.RescaleIntercept = a.inter
        ds.PixelData = np.ascontiguousarray(pixels).tobytes()
        ds.is_little_endian = True
        ds.is_implicit_VR = False
        if a.rle:
            ds.compress(RLELossless)
        ds.save_as(path, write_like_original=False)
    if a.dicomdir:
        file_set = FileSet()
        for name in sorted(os.listdir(out_dir)):
            file_set.add(os.path.join(out_dir, name))
        file_set.write(a.dir)
        shutil.rmtree(out_dir)


if __name__ == "__main__":
    main()
