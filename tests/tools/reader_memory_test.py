"""Every reader streams: a 131 MB volume (256 x 256 x 1000 int16, 4x the 32 MiB ingest budget) written
by the formats' own writers (a 1,000-slice DICOM series by pydicom, HDF5 with chunks of 7 x 33 x 45
not aligned with any z-slab plus gzip by h5py, a .nii.gz by nibabel, a multi-page TIFF by tifffile)
ingests with about the peak RSS of the raw file (within 24 MiB: libhdf5 keeps its chunk cache, one
layer of chunks, and its own free lists, 8-17 MiB in these runs) and below the volume's size (no reader
holds it whole; the process itself is ~30 MiB), and reads back exactly (a slice extracted from each store against numpy).

usage: reader_memory_test.py VOXSTORE_BINARY WORK_DIR SOURCES_TEST_DIR   (exit 77: skipped, saying why)
"""
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
    import h5py
    import nibabel as nib
    import tifffile
except ImportError as e:
    print(f"skipped: {e.name} is not installed (python3-numpy, -h5py, -nibabel, -tifffile)")
    sys.exit(77)

BIN, WORK, SOURCES = sys.argv[1], sys.argv[2], sys.argv[3]
DIMS = (256, 256, 1000)  # x, y, z
BUDGET = "32M"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


# Started from a small launcher process: a child's ru_maxrss includes the high-water mark of the
# process it was forked from (the kernel keeps it across exec), and this one holds the volume.
LAUNCHER = """
import os, subprocess, sys
child = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
err = child.stderr.read()
_, status, usage = os.wait4(child.pid, 0)
sys.stderr.write(err)
print(os.waitstatus_to_exitcode(status), usage.ru_maxrss)
"""


def peak_rss_mib(*args):
    """Runs voxstore; returns (exit status, stderr, its peak resident set in MiB)."""
    r = subprocess.run([sys.executable, "-c", LAUNCHER, BIN, *args], capture_output=True, text=True, check=True)
    code, kib = r.stdout.split()
    return int(code), r.stderr, int(kib) / 1024.0


def write_inputs(volume):
    """volume is indexed [z, y, x]; returns {label: ingest arguments}."""
    inputs = {}
    raw = os.path.join(WORK, "v_%dx%dx%d_int16.raw" % DIMS)
    volume.astype("<i2").tofile(raw)
    inputs["raw"] = [raw]
    series = os.path.join(WORK, "dicom")
    subprocess.run([sys.executable, os.path.join(SOURCES, "write_dicom.py"), raw, series, "--dims",
                    "%d,%d,%d" % DIMS, "--dtype", "int16", "--series", "1.2.826.0.1.3680043.2.1125.1"],
                   check=True)
    inputs["dicom (1,000 slices)"] = [series]
    h5 = os.path.join(WORK, "v.h5")
    with h5py.File(h5, "w") as f:
        f.create_dataset("/scan/density", data=volume, chunks=(7, 33, 45), compression="gzip", compression_opts=1)
    inputs["hdf5 (chunks 7x33x45, gzip)"] = [h5, "--dataset", "/scan/density"]
    nii = os.path.join(WORK, "v.nii.gz")
    nib.save(nib.Nifti1Image(volume.transpose(), np.eye(4)), nii)  # nibabel indexes [x, y, z]
    inputs["nifti .nii.gz"] = [nii]
    tif = os.path.join(WORK, "v.tif")
    tifffile.imwrite(tif, volume)  # one page per z
    inputs["tiff (1,000 pages)"] = [tif]
    return inputs


def extracted_slice(store, z):
    out = os.path.join(WORK, "slice.raw")
    r = subprocess.run([BIN, "extract", "--store", store, "--timestep", "0", "--box", "0,0,%d:%d,%d,%d" % (z, DIMS[0], DIMS[1], z + 1),
                        "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return np.fromfile(out, dtype="<i2").reshape(DIMS[1], DIMS[0])


def main():
    if "libasan" in subprocess.run(["ldd", BIN], capture_output=True, text=True).stdout:
        print("skipped: a sanitized build (its shadow memory and quarantine are not the readers' memory)")
        return 77
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    x, y, z = DIMS
    zz, yy, xx = np.meshgrid(np.arange(z), np.arange(y), np.arange(x), indexing="ij", sparse=True)
    volume = ((xx * 7 + yy * 13 + zz * 29) % 3001 - 1000).astype(np.int16)  # every metacell stored
    inputs = write_inputs(volume)
    input_mib = volume.nbytes / 2**20
    rss = {}
    for label, args in inputs.items():
        store = os.path.join(WORK, "store_" + str(len(rss)))
        code, err, rss[label] = peak_rss_mib("ingest", "--input", *args, "--store", store, "--timestep", "0",
                                             "--memory-budget", BUDGET)
        check(code == 0, f"{label}: ingest exits 0 ({err.strip()})")
        print(f"{label}: peak RSS {rss[label]:.1f} MiB (input {input_mib:.0f} MiB, budget {BUDGET})")
        if code == 0:
            for k in (0, 457, z - 1):
                check(np.array_equal(extracted_slice(store, k), volume[k]), f"{label}: slice z={k} reads back")
        shutil.rmtree(store, ignore_errors=True)
    for label, mib in rss.items():
        check(mib <= rss["raw"] + 24, f"{label}: peak RSS {mib:.1f} MiB within 24 MiB of raw's {rss['raw']:.1f}")
        check(mib < input_mib, f"{label}: peak RSS {mib:.1f} MiB below the {input_mib:.0f} MiB volume (never held whole)")
    print("reader memory: %d failures" % len(failures))
    if not failures:
        shutil.rmtree(WORK)  # 0.6 GB of inputs
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
