"""Writes the seeds of the nifti_header and tiff_stack targets with nibabel and tifffile.

usage: write_format_seeds.py SPHERE OUT   (SPHERE: write_seeds' 9x9x9 uint8 sphere, raw)

OUT gets nifti_header/{nifti1_uint8.nii, nifti2_int16_scaled.nii, nifti1_float32_4d.nii.gz} and
tiff_stack/{strips_uint8.tif, tiles_zlib_uint16.tif, bigtiff_float32.tif}.
"""
import gzip
import io
import os
import sys

import nibabel as nib
import numpy as np
import tifffile


def main():
    sphere = np.fromfile(sys.argv[1], dtype=np.uint8).reshape(9, 9, 9)  # z, y, x
    out = sys.argv[2]
    xyz = sphere.transpose()  # nibabel's x, y, z
    os.makedirs(os.path.join(out, "nifti_header"), exist_ok=True)
    os.makedirs(os.path.join(out, "tiff_stack"), exist_ok=True)

    nib.save(nib.Nifti1Image(xyz, np.eye(4)), os.path.join(out, "nifti_header", "nifti1_uint8.nii"))
    scaled = nib.Nifti2Image(xyz.astype(np.int16) - 100, np.eye(4))
    scaled.header.set_slope_inter(2.0, -1024.0)
    nib.save(scaled, os.path.join(out, "nifti_header", "nifti2_int16_scaled.nii"))
    four_d = np.stack([xyz, 255 - xyz], axis=-1).astype(np.float32)
    # gzip without a time stamp, so the seed is the same on every run
    image = nib.Nifti1Image(four_d, np.eye(4))
    plain = io.BytesIO()
    file_map = nib.Nifti1Image.make_file_map({"image": plain, "header": plain})
    image.to_file_map(file_map)
    with open(os.path.join(out, "nifti_header", "nifti1_float32_4d.nii.gz"), "wb") as f:
        f.write(gzip.compress(plain.getvalue(), mtime=0))

    tiff = os.path.join(out, "tiff_stack")
    tifffile.imwrite(os.path.join(tiff, "strips_uint8.tif"), sphere, photometric="minisblack", rowsperstrip=3)
    tifffile.imwrite(os.path.join(tiff, "tiles_zlib_uint16.tif"), sphere.astype(np.uint16) * 200,
                     photometric="minisblack", tile=(16, 16), compression="zlib")
    tifffile.imwrite(os.path.join(tiff, "bigtiff_float32.tif"), sphere.astype(np.float32) / 7, bigtiff=True,
                     photometric="minisblack")


if __name__ == "__main__":
    main()
