"""`voxstore ingest` of NIfTI and TIFF files written by their own writers (nibabel, tifffile), read
back with `voxstore extract` and compared voxel for voxel with what those libraries read:
nibabel's get_fdata() (scl_slope/scl_inter applied) for every volume of 3-D and 4-D files (the 4-D
ones ingested as a time series, `--timesteps 0:T-1`), NIfTI-1 and NIfTI-2, .nii, .nii.gz and
.hdr/.img, every datatype we read, and the sample type the rescale rule picks; tifffile's imread
(every page) for multi-page, BigTIFF and tiled stacks and a directory of TIFF slices. Datatypes we do not read,
and truncated files, are refused with one line and a non-zero exit.

usage: nifti_tiff_ingest_test.py VOXSTORE_BINARY WORK_DIR   (exit 77: skipped, saying why)
"""
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
    import nibabel as nib
    import tifffile
except ImportError as e:
    print(f"skipped: {e.name} is not installed (python3-numpy, python3-nibabel, python3-tifffile)")
    sys.exit(77)

BIN, WORK = sys.argv[1], sys.argv[2]
TYPES = {"uint8": np.uint8, "int16": np.int16, "uint16": np.uint16, "float32": np.float32}
failures = []


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True)


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def extract(store, t, dims, dtype):
    """Step t of `store` as a numpy array indexed [x, y, z]."""
    out = os.path.join(WORK, "box.raw")
    r = run("extract", "--store", store, "--timestep", str(t), "--box", "0,0,0:%d,%d,%d" % dims, "--out", out)
    assert r.returncode == 0, r.stderr
    return np.fromfile(out, dtype=np.dtype(dtype).newbyteorder("<")).reshape(dims[::-1]).transpose()


def store_type(store):
    r = run("info", "--store", store)
    assert r.returncode == 0, r.stderr
    for name in TYPES:
        if " " + name in r.stdout:
            return name
    raise AssertionError("no sample type in info: " + r.stdout)


def ingest_and_compare(path, label):
    image = nib.load(path)
    expected = image.get_fdata()  # float64, scaling applied, [x, y, z(, t)]
    dims = image.shape[:3]
    steps = image.shape[3] if image.ndim == 4 else 1
    store = os.path.join(WORK, "s_" + label)
    shutil.rmtree(store, ignore_errors=True)
    args = ["ingest", "--store", store, "--input", path]
    if steps > 1:
        args += ["--timesteps", "0:%d" % (steps - 1)]
    r = run(*args)
    check(r.returncode == 0, f"{label}: ingest failed: {r.stderr.strip()}")
    if r.returncode != 0:
        return None
    dtype = store_type(store)
    for t in range(steps):
        got = extract(store, t, dims, TYPES[dtype])
        want = expected[..., t] if steps > 1 else expected
        if dtype != "float32":
            want = np.rint(want)
        check(np.array_equal(got.astype(np.float64), want.astype(np.float32).astype(np.float64)),
              f"{label}: step {t} differs from nibabel's get_fdata()")
    return dtype


def nifti_cases():
    rng = np.random.default_rng(19)
    shape3, shape4 = (11, 7, 9), (11, 7, 9, 3)
    for version, cls, pair_cls in ((1, nib.Nifti1Image, nib.Nifti1Pair), (2, nib.Nifti2Image, nib.Nifti2Pair)):
        for name, dtype in TYPES.items():
            info = np.iinfo(dtype) if name != "float32" else None
            lo, hi = (info.min, info.max) if info else (-1000.0, 1000.0)
            for shape in (shape3, shape4):
                data = (rng.uniform(lo, hi, shape) if info is None else rng.integers(lo, hi, shape, endpoint=True))
                data = data.astype(dtype)
                for ext, klass in ((".nii", cls), (".nii.gz", cls), (".hdr", pair_cls)):
                    label = f"v{version}_{name}_{len(shape)}d{ext.replace('.', '_')}"
                    path = os.path.join(WORK, label + ext)
                    nib.save(klass(data, np.eye(4)), path)
                    got = ingest_and_compare(path, label)
                    check(got in (None, name), f"{label}: stored as {got}, expected {name} (no scaling)")
    # scl_slope / scl_inter: the type the rule picks (README: int16, then uint16, then float32).
    for stored, slope, inter, expected in ((np.uint8, 2, -100, "int16"), (np.uint8, 200, 1000, "uint16"),
                                           (np.int16, 1, -1024, "float32"), (np.uint16, 0.5, 3, "float32"),
                                           (np.uint8, 1, 1024, "int16")):
        data = rng.integers(0, 200, shape4).astype(stored)
        image = nib.Nifti1Image(data, np.eye(4))
        image.header.set_slope_inter(slope, inter)
        label = f"scaled_{np.dtype(stored).name}_{slope}_{inter}".replace(".", "p").replace("-", "m")
        path = os.path.join(WORK, label + ".nii.gz")
        nib.save(image, path)
        got = ingest_and_compare(path, label)
        check(got == expected, f"{label}: stored as {got}, expected {expected}")


def refused_cases():
    data = np.arange(11 * 7 * 9).reshape(11, 7, 9)
    for dtype in (np.int8, np.int32, np.uint32, np.int64, np.float64, np.complex64):
        path = os.path.join(WORK, "refused_%s.nii" % np.dtype(dtype).name)
        header = nib.Nifti1Header()
        header.set_data_dtype(dtype)
        nib.save(nib.Nifti1Image(data.astype(dtype), np.eye(4), header=header), path)
        r = run("ingest", "--store", os.path.join(WORK, "refused"), "--input", path)
        lines = r.stderr.strip().splitlines()
        check(r.returncode != 0 and len(lines) == 1 and "is not supported" in lines[0] and path in lines[0],
              f"{np.dtype(dtype).name}: expected a one-line refusal, got {r.returncode}: {r.stderr!r}")
    good = os.path.join(WORK, "good.nii")
    nib.save(nib.Nifti1Image(data.astype(np.int16), np.eye(4)), good)
    whole = open(good, "rb").read()
    for label, content in (("truncated_header", whole[:200]), ("truncated_data", whole[:-100]),
                           ("wrong_dims", whole[:42] + (30000).to_bytes(2, "little") + whole[44:])):
        path = os.path.join(WORK, label + ".nii")
        open(path, "wb").write(content)
        r = run("ingest", "--store", os.path.join(WORK, "refused"), "--input", path)
        lines = r.stderr.strip().splitlines()
        check(r.returncode != 0 and len(lines) == 1 and path in lines[0],
              f"{label}: expected a one-line error naming the file, got {r.returncode}: {r.stderr!r}")
    # NIfTI-1 with a rank neither byte order makes valid: our line only, not also libnifti2's.
    path = os.path.join(WORK, "rank1.nii")
    open(path, "wb").write(whole[:40] + (900).to_bytes(2, "little") + whole[42:])
    r = run("ingest", "--store", os.path.join(WORK, "refused"), "--input", path)
    check(r.returncode != 0 and r.stderr.strip() == f"voxstore ingest: {path}: NIfTI-1 header: dim[0] = 900, "
          "expected 1 to 7", f"NIfTI-1 dim[0]: {r.returncode}: {r.stderr!r}")
    # NIfTI-2 with a huge dim[0]: libnifti2 itself would read past its header (tests/fuzz finding).
    two = os.path.join(WORK, "good2.nii")
    nib.save(nib.Nifti2Image(data.astype(np.int16), np.eye(4)), two)
    whole2 = open(two, "rb").read()
    path = os.path.join(WORK, "rank.nii")
    open(path, "wb").write(whole2[:16] + (8323075).to_bytes(8, "little") + whole2[24:])
    r = run("ingest", "--store", os.path.join(WORK, "refused"), "--input", path)
    check(r.returncode != 0 and r.stderr.strip() == f"voxstore ingest: {path}: NIfTI-2 header: dim[0] = 8323075, "
          "expected 1 to 7", f"NIfTI-2 dim[0]: {r.returncode}: {r.stderr!r}")
    # A 4-D series asked for more volumes than the file holds: one line, and nothing published.
    path = os.path.join(WORK, "four.nii")
    nib.save(nib.Nifti1Image(np.zeros((5, 5, 5, 2), np.uint8), np.eye(4)), path)
    store = os.path.join(WORK, "s_four")
    r = run("ingest", "--store", store, "--input", path, "--timesteps", "0:2")
    check(r.returncode != 0 and "volume 2 out of range; the file holds 2 volumes" in r.stderr
          and not os.path.exists(os.path.join(store, "catalog.json")),
          f"4-D beyond its volumes: {r.returncode}: {r.stderr!r}")


def tiff_cases():
    rng = np.random.default_rng(20)
    for name, dtype in (("uint8", np.uint8), ("uint16", np.uint16), ("float32", np.float32)):
        stack = (rng.uniform(-5, 5, (6, 21, 37)) if name == "float32" else
                 rng.integers(0, np.iinfo(dtype).max, (6, 21, 37), endpoint=True)).astype(dtype)
        variants = {"pages": {}, "bigtiff": {"bigtiff": True}, "tiles": {"tile": (16, 16), "compression": "zlib"}}
        for variant, options in variants.items():
            path = os.path.join(WORK, f"stack_{name}_{variant}.tif")
            bigtiff = options.pop("bigtiff", False)
            with tifffile.TiffWriter(path, bigtiff=bigtiff) as w:
                for page in stack:
                    w.write(page, photometric="minisblack", contiguous=False, **options)
            with tifffile.TiffFile(path) as tif:  # every page, whatever series tifffile groups them in
                want = np.stack([page.asarray() for page in tif.pages])
            compare_tiff(path, [], want, name, f"tiff {name} {variant}")
        slices = os.path.join(WORK, f"slices_{name}")
        os.makedirs(slices, exist_ok=True)
        for z, page in enumerate(stack):
            tifffile.imwrite(os.path.join(slices, "img_%03d.tif" % z), page, photometric="minisblack")
        want = np.stack([tifffile.imread(os.path.join(slices, "img_%03d.tif" % z)) for z in range(len(stack))])
        compare_tiff(slices, ["--slices", "img_%03d.tif"], want, name, f"tiff slices {name}")


def compare_tiff(path, extra, want, dtype, label):  # want: [z, y, x] as tifffile reads it
    store = os.path.join(WORK, "s_" + label.replace(" ", "_"))
    shutil.rmtree(store, ignore_errors=True)
    r = run("ingest", "--store", store, "--input", path, *extra)
    check(r.returncode == 0, f"{label}: ingest failed: {r.stderr.strip()}")
    if r.returncode == 0:
        got = extract(store, 0, want.shape[::-1], TYPES[dtype]).transpose()
        check(np.array_equal(got, want), f"{label}: voxels differ from tifffile's imread")


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    nifti_cases()
    refused_cases()
    tiff_cases()
    if failures:
        print(f"{len(failures)} failures")
        return 1
    print("all NIfTI and TIFF round trips match nibabel and tifffile")
    return 0


if __name__ == "__main__":
    sys.exit(main())
