"""`voxstore info` and `query --units world` against the writers' own geometry: a NIfTI file with
an oblique, mirroring sform written by nibabel (world = nibabel's `affine` applied to the voxel
indices), one with only a qform, and a DICOM series written by pydicom with oblique
ImageOrientationPatient and a rescale (world = patient coordinates computed here from the files'
ImagePositionPatient, ImageOrientationPatient and PixelSpacing, read back with pydicom), and a
MetaImage written by VTK's vtkMetaImageWriter (world = origin + index × spacing as VTK's
vtkMetaImageReader reads the file back, in ITK's LPS). Every
vertex of the world mesh must be the writer's mapping of the same vertex of the voxel mesh, the
normals its normal transform, and triangles keep facing the normals' side.

usage: world_units_test.py VOXSTORE_BINARY WORK_DIR SOURCES_TEST_DIR   (exit 77: skipped, saying why)
"""
import json
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
    import nibabel as nib
    import pydicom
except ImportError as e:
    print(f"skipped: {e.name} is not installed (python3-numpy, python3-nibabel, python3-pydicom)")
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mesh_formats_test import read_ply  # noqa: E402  (the project's numpy PLY parser)

BIN, WORK, SOURCES = sys.argv[1], sys.argv[2], sys.argv[3]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(*args):
    r = subprocess.run([BIN, *args], capture_output=True, text=True)
    assert r.returncode == 0, (args, r.stderr)
    return r.stdout


def blob(shape):
    """A ball off the centre, so the surface is closed and asymmetric, [x, y, z] order."""
    x, y, z = np.meshgrid(*(np.arange(n, dtype=float) for n in shape), indexing="ij")
    return 200.0 * np.exp(-((x - 9) ** 2 + (y - 7) ** 2 + (z - 6) ** 2) / 20.0)


def meshes(store, iso):
    """The voxel and world meshes of step 0, with normals."""
    out = {}
    for units in ("voxel", "world"):
        path = os.path.join(WORK, units + ".ply")
        run("query", "--store", store, "--iso", str(iso), "--normals", "--units", units, "--out", path)
        out[units] = read_ply(path)
    return out["voxel"], out["world"]


def check_mesh(label, store, iso, to_world, linear):
    """to_world: (n, 3) voxel points → world points; linear: the 3 × 3 linear part."""
    voxel, world = meshes(store, iso)
    check(len(voxel.triangles) > 100, f"{label}: a surface ({len(voxel.triangles)} triangles)")
    expected = to_world(voxel.points.astype(float))
    error = np.abs(world.points - expected).max()
    check(error < 1e-3 * max(1.0, np.abs(expected).max()), f"{label}: vertices are the writer's mapping (max error {error})")
    normals = voxel.normals @ np.linalg.inv(linear)  # rows: n^T A^-1, i.e. (A^-T n)^T
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    check(np.abs(world.normals - normals).max() < 1e-4, f"{label}: normals transformed by A^-T")
    # The winding's normal must keep its side relative to the normals (A^-T n for the world mesh,
    # computed here), as in voxel space: a mirroring affine must reverse the winding.
    def facing(mesh, vertex_normals):
        c = mesh.corners()
        face = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
        return np.sign(np.einsum("ij,ij->i", face, vertex_normals[mesh.triangles].sum(axis=1)))
    agree = (facing(voxel, voxel.normals) == facing(world, normals)).mean()
    check(agree > 0.99, f"{label}: triangles keep facing their normals' side ({agree:.3f})")
    check(np.array_equal(voxel.triangles.shape, world.triangles.shape), f"{label}: same triangle count")


def info_json(store):
    return json.loads(run("info", "--store", store, "--json"))


def nifti_case(name, set_form):
    volume = blob((16, 14, 12)).astype(np.int16)
    image = nib.Nifti1Image(volume, None)
    set_form(image)
    path = os.path.join(WORK, name + ".nii.gz")
    nib.save(image, path)
    affine = nib.load(path).affine
    store = os.path.join(WORK, name + ".store")
    run("ingest", "--input", path, "--store", store, "--timestep", "0")
    info = info_json(store)
    world = info.get("world", {})
    check(world.get("space") == "RAS", f"{name}: info says the world is RAS ({world})")
    stored = np.array(world.get("voxel_to_world", [0] * 12)).reshape(3, 4)
    check(np.abs(stored - affine[:3]).max() < 1e-5, f"{name}: info's affine is nibabel's\n{stored}\n{affine}")
    check("world (RAS)" in run("info", "--store", store), f"{name}: the text info shows the world")
    check_mesh(name, store, 100, lambda p: p @ affine[:3, :3].T + affine[:3, 3], affine[:3, :3])


def oblique_mirroring_sform(image):
    c, s = np.cos(0.4), np.sin(0.4)
    rotation = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]) @ np.array([[1, 0, 0], [0, c, s], [0, -s, c]])
    affine = np.eye(4)
    affine[:3, :3] = rotation @ np.diag([-0.8, 1.1, 2.5])  # x mirrored: det < 0
    affine[:3, 3] = [12.5, -40.0, 7.25]
    image.set_sform(affine, code=2)
    image.set_qform(None, code=0)


def qform_only(image):
    affine = np.diag([1.5, 1.5, 3.0, 1.0])
    affine[:3, 3] = [-20.0, 5.0, 100.0]
    image.set_qform(affine, code=1)
    image.set_sform(None, code=0)


def dicom_case():
    volume = blob((16, 14, 12)).astype(np.int16)
    raw = os.path.join(WORK, "dicom.raw")
    volume.transpose().astype("<i2").tofile(raw)  # x fastest
    series = os.path.join(WORK, "dicom")
    c, s = np.cos(0.3), np.sin(0.3)
    orientation = [c, s, 0.0, -0.6 * s, 0.6 * c, 0.8]  # row and column directions, orthonormal, oblique
    subprocess.run([sys.executable, os.path.join(SOURCES, "write_dicom.py"), raw, series, "--dims", "16,14,12",
                    "--dtype", "int16", "--series", "1.2.3.4", "--spacing", "0.7,0.9,2.0",
                    "--orientation", ",".join(map(str, orientation)), "--slope", "1", "--inter", "-1024"],
                   check=True)
    files = [pydicom.dcmread(os.path.join(series, f)) for f in os.listdir(series)]
    row, column = (np.array([float(v) for v in files[0].ImageOrientationPatient[i:i + 3]]) for i in (0, 3))
    normal = np.cross(row, column)
    positions = sorted((np.array([float(v) for v in f.ImagePositionPatient]) for f in files),
                       key=lambda p: p @ normal)
    row_spacing, column_spacing = (float(v) for v in files[0].PixelSpacing)
    store = os.path.join(WORK, "dicom.store")
    run("ingest", "--input", series, "--store", store, "--timestep", "0")
    info = info_json(store)
    check(info.get("world", {}).get("space") == "LPS", f"dicom: info says the world is LPS ({info.get('world')})")
    check(info.get("rescale") == {"slope": 1.0, "intercept": -1024.0}, f"dicom: info shows the rescale ({info.get('rescale')})")
    check("rescaled at ingest" in run("info", "--store", store), "dicom: the text info shows the rescale")

    def patient(p):  # fractional slice index: between the two slices' positions
        k0 = np.clip(np.floor(p[:, 2]).astype(int), 0, len(positions) - 2)
        f = (p[:, 2] - k0)[:, None]
        ipp = np.array(positions)
        origin = ipp[k0] * (1 - f) + ipp[k0 + 1] * f
        return origin + p[:, :1] * column_spacing * row + p[:, 1:2] * row_spacing * column

    step = (positions[-1] - positions[0]) / (len(positions) - 1)
    check(abs(np.linalg.norm(step) - 2.0) < 1e-6, f"dicom: slices 2.0 apart ({step})")
    check(abs(info["spacing"][2] - 2.0) < 1e-6, f"dicom: spacing z from the positions ({info['spacing']})")
    linear = np.column_stack([row * column_spacing, column * row_spacing, step])
    check_mesh("dicom", store, -1024 + 100, patient, linear)


def metaimage_case():
    try:
        import vtk
        from vtk.util import numpy_support
    except ImportError:
        print("metaimage: skipped, python3-vtk9 is not installed")
        return
    shape, spacing, origin = (16, 14, 12), (0.7, 1.3, 2.1), (-35.0, 12.5, 80.0)
    image = vtk.vtkImageData()
    image.SetDimensions(*shape)
    image.SetSpacing(*spacing)
    image.SetOrigin(*origin)
    samples = blob(shape).astype(np.uint8).transpose(2, 1, 0).ravel()  # VTK's point order: x fastest
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(samples))
    writer = vtk.vtkMetaImageWriter()
    path = os.path.join(WORK, "vtk.mhd")
    writer.SetFileName(path)
    writer.SetRAWFileName(os.path.join(WORK, "vtk.raw"))
    writer.SetInputData(image)
    writer.Write()
    reader = vtk.vtkMetaImageReader()  # the geometry as VTK reads its file back (spacing in float)
    reader.SetFileName(path)
    reader.Update()
    spacing, origin = reader.GetOutput().GetSpacing(), reader.GetOutput().GetOrigin()
    store = os.path.join(WORK, "metaimage.store")
    run("ingest", "--input", path, "--store", store, "--timestep", "0")
    world = info_json(store).get("world", {})
    expected = np.hstack([np.diag(spacing), np.array(origin)[:, None]])
    stored = np.array(world.get("voxel_to_world", [0] * 12)).reshape(3, 4)
    check(world.get("space") == "LPS", f"metaimage: info says the world is LPS ({world})")
    check(np.abs(stored - expected).max() < 1e-9, f"metaimage: info's affine is VTK's origin and spacing\n{stored}")
    check_mesh("metaimage", store, 100, lambda p: p * np.array(spacing) + np.array(origin), np.diag(spacing))


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    nifti_case("sform", oblique_mirroring_sform)
    nifti_case("qform", qform_only)
    dicom_case()
    metaimage_case()
    raw_store = os.path.join(WORK, "sform.store")
    r = subprocess.run([BIN, "query", "--store", raw_store, "--iso", "100", "--units", "feet", "--out", "x.ply"],
                       capture_output=True, text=True)
    check(r.returncode != 0 and "--units 'feet'" in r.stderr and r.stderr.count("\n") == 1,
          f"--units feet is refused in one line ({r.stderr!r})")
    print("world units: %d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
