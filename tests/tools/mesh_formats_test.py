"""`voxstore query --out` in every mesh format, read back by independent readers: VTK's
(python3-vtk9: vtkPLYReader, vtkSTLReader, vtkOBJReader, vtkGLTFReader) and the numpy parsers
below, which also validate the glb container (chunks, alignment, byte lengths, accessors). Every
format must hold the triangles of the PLY of the same query, coordinate for coordinate.

usage: mesh_formats_test.py VOXSTORE_BINARY WORK_DIR   (exit 77: skipped, saying why)
"""
import json
import os
import shutil
import struct
import subprocess
import sys

try:
    import numpy as np
except ImportError:
    print("skipped: python3-numpy is not installed")
    sys.exit(77)
try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:  # the numpy parsers still run
    vtk = None


def run(binary, *args):
    return subprocess.run([binary, *args], check=True, capture_output=True, text=True).stdout


class Mesh:
    """Vertices (n, 3), optional normals (n, 3) and triangles (m, 3) as a file stores them."""

    def __init__(self, points, triangles, normals=None):
        self.points, self.triangles, self.normals = points, triangles, normals

    def corners(self):
        return self.points[self.triangles]  # (m, 3, 3): each triangle's coordinates in order


def read_ply(path):
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    assert header[1] == "format binary_little_endian 1.0", header
    n = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    m = int(next(l for l in header if l.startswith("element face")).split()[2])
    props = sum(1 for l in header if l.startswith("property float"))
    vertices = np.frombuffer(data, "<f4", n * props, end).reshape(n, props)
    faces = np.frombuffer(data, np.dtype([("k", "u1"), ("v", "<i4", 3)]), m, end + 4 * n * props)
    assert (faces["k"] == 3).all() and len(data) == end + 4 * n * props + 13 * m
    return Mesh(vertices[:, :3], faces["v"].astype(np.int64), vertices[:, 3:] if props == 6 else None)


def read_stl(path):
    with open(path, "rb") as f:
        data = f.read()
    assert not data.startswith(b"solid"), "a binary STL must not start like an ASCII one"
    m, = struct.unpack_from("<I", data, 80)
    assert len(data) == 84 + 50 * m, (len(data), m)
    records = np.frombuffer(data, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), m, 84)
    corners = records["v"]
    # The facet normal is the unit normal of the vertex order.
    cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]).astype(np.float64)
    length = np.linalg.norm(cross, axis=1)
    ok = length > 1e-12
    assert np.allclose(records["n"][ok], cross[ok] / length[ok, None], atol=1e-4), "STL facet normals"
    return corners


def read_obj(path):
    v, vn, f = [], [], []
    with open(path) as lines:
        for line in lines:
            kind, *rest = line.split()
            if kind == "v":
                v.append([float(x) for x in rest])
            elif kind == "vn":
                vn.append([float(x) for x in rest])
            elif kind == "f":
                refs = [r.split("//") for r in rest]
                assert all(len(r) == 1 or r[0] == r[1] for r in refs), line
                f.append([int(r[0]) - 1 for r in refs])
            else:
                assert kind == "#", line
    to = lambda rows, dtype: np.array(rows, dtype).reshape(-1, 3)
    return Mesh(to(v, np.float32), to(f, np.int64), to(vn, np.float32) if vn else None)


def read_glb(path):
    """Parses and validates a glb file: the container, then the one mesh's accessors."""
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<4sII", data)
    assert (magic, version, length) == (b"glTF", 2, len(data)), (magic, version, length, len(data))
    json_length, json_type = struct.unpack_from("<I4s", data, 12)
    assert json_type == b"JSON" and json_length % 4 == 0
    text = data[20:20 + json_length]
    assert text.rstrip(b" ") == text.rstrip(), "JSON chunk padded with spaces"
    gltf = json.loads(text)
    assert gltf["asset"]["version"] == "2.0"
    at = 20 + json_length
    if at == len(data):
        assert "meshes" not in gltf and "buffers" not in gltf
        return Mesh(np.zeros((0, 3), np.float32), np.zeros((0, 3), np.int64))
    bin_length, bin_type = struct.unpack_from("<I4s", data, at)
    assert bin_type == b"BIN\0" and bin_length % 4 == 0 and at + 8 + bin_length == len(data)
    binary = data[at + 8:]
    buffer, = gltf["buffers"]
    assert "uri" not in buffer and bin_length - 3 <= buffer["byteLength"] <= bin_length
    primitive, = gltf["meshes"][0]["primitives"]
    assert primitive.get("mode", 4) == 4

    def accessor(index, component, kind, width):
        a = gltf["accessors"][index]
        view = gltf["bufferViews"][a["bufferView"]]
        assert (a["componentType"], a["type"]) == (component, kind), a
        assert view["byteOffset"] + view["byteLength"] <= buffer["byteLength"]
        offset = view["byteOffset"] + a.get("byteOffset", 0)
        stride = view.get("byteStride", 4 * width)
        assert offset % 4 == 0 and stride % 4 == 0
        assert a.get("byteOffset", 0) + stride * (a["count"] - 1) + 4 * width <= view["byteLength"]
        dtype = "<f4" if component == 5126 else "<u4"
        rows = np.ndarray((a["count"], width), dtype, binary, offset, (stride, 4))
        return a, view, np.array(rows)

    pa, pview, points = accessor(primitive["attributes"]["POSITION"], 5126, "VEC3", 3)
    assert pview["target"] == 34962
    # Bounds as float32, as glTF's validator compares them (the JSON holds the shortest decimal).
    bounds = np.array([pa["min"], pa["max"]], np.float32)
    assert np.array_equal(bounds, [points.min(axis=0), points.max(axis=0)]), ("POSITION min/max", bounds)
    ia, iview, indices = accessor(primitive["indices"], 5125, "SCALAR", 1)
    assert iview["target"] == 34963 and "byteStride" not in iview and ia["count"] % 3 == 0
    assert indices.max() < pa["count"]
    normals = None
    if "NORMAL" in primitive["attributes"]:
        _, _, normals = accessor(primitive["attributes"]["NORMAL"], 5126, "VEC3", 3)
        assert np.allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-5), "glTF normals must be unit vectors"
    return Mesh(points, indices.reshape(-1, 3).astype(np.int64), normals)


def vtk_polydata(path):
    reader = {".ply": vtk.vtkPLYReader, ".stl": vtk.vtkSTLReader, ".obj": vtk.vtkOBJReader,
              ".glb": vtk.vtkGLTFReader}[os.path.splitext(path)[1]]()
    reader.SetFileName(path)
    if isinstance(reader, vtk.vtkSTLReader):
        reader.MergingOff()  # merging points drops the triangles it makes degenerate
    reader.Update()
    out = reader.GetOutput()
    if isinstance(out, vtk.vtkMultiBlockDataSet):  # glTF: scenes → nodes → meshes
        append = vtk.vtkAppendPolyData()
        it = out.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            append.AddInputData(it.GetCurrentDataObject())
            it.GoToNextItem()
        append.Update()
        out = append.GetOutput()
    return out


def vtk_corners(polydata):
    if polydata.GetNumberOfCells() == 0:
        return np.zeros((0, 3, 3), np.float32)
    points = vtk_to_numpy(polydata.GetPoints().GetData()).astype(np.float32)
    cells = vtk_to_numpy(polydata.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    return points[cells]


def check_mesh(work, binary, store, iso, normals):
    base = os.path.join(work, "mesh_iso%g%s" % (iso, "_normals" if normals else ""))
    flags = ["--normals"] if normals else []
    for ext in ("ply", "stl", "obj", "glb"):
        run(binary, "query", "--store", store, "--iso", str(iso), "--out", base + "." + ext, *flags)
    ply = read_ply(base + ".ply")
    failures = []

    def expect(ok, what):
        if not ok:
            failures.append("iso %g%s: %s" % (iso, " --normals" if normals else "", what))

    stl = read_stl(base + ".stl")
    expect(np.array_equal(stl, ply.corners()), "STL triangles differ from the PLY's")
    for ext, reader in (("obj", read_obj), ("glb", read_glb)):
        mesh = reader(base + "." + ext)
        expect(len(mesh.points) == (len(ply.points) if len(ply.triangles) else 0), ext + " vertex count")
        expect(np.array_equal(mesh.corners(), ply.corners()), ext + " triangles differ from the PLY's")
        if normals and len(ply.triangles):
            expect(mesh.normals is not None and np.array_equal(mesh.normals, ply.normals), ext + " normals")
    # VTK 9.1's glTF reader refuses a glb without a BIN chunk, which glTF allows (and asks for when
    # the buffer is empty): an empty mesh is checked by the parsers above only.
    if vtk is not None and len(ply.triangles):
        reference = vtk_corners(vtk_polydata(base + ".ply"))
        expect(np.array_equal(reference, ply.corners()), "vtkPLYReader disagrees with the PLY parser")
        for ext in ("stl", "obj", "glb"):
            expect(np.array_equal(vtk_corners(vtk_polydata(base + "." + ext)), reference),
                   "VTK reads other triangles from the %s than from the PLY" % ext)
    for name in os.listdir(work):
        expect(not name.endswith(".tmp"), "temporary file %s left behind" % name)
    print("iso %g%s: %d triangles, %d vertices" % (iso, " --normals" if normals else "", len(ply.triangles),
                                                    len(ply.points)))
    return failures


def main():
    binary, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    if vtk is None:
        print("note: python3-vtk9 is not installed; only the numpy parsers read the meshes")
    volume = os.path.join(work, "sphere.raw")
    run(binary, "synth", "--kind", "sphere", "--dims", "33,30,27", "--type", "uint8", "--out", volume)
    store = os.path.join(work, "sphere.store")
    run(binary, "ingest", "--input", volume[:-4] + ".nhdr", "--store", store)
    # A closed surface, one cut by the volume's faces, and none at all (an empty mesh).
    failures = []
    for iso, normals in ((128, False), (128, True), (40, False), (0, False)):
        failures += check_mesh(work, binary, store, iso, normals)
    # A sweep names each mesh before its extension, so the format stays the one asked for.
    run(binary, "query", "--store", store, "--iso", "40,128", "--out", os.path.join(work, "sweep.glb"))
    for name in ("sweep_t0_iso40.glb", "sweep_t0_iso128.glb"):
        if not os.path.exists(os.path.join(work, name)):
            failures.append("the sweep wrote no " + name)
    # A partitioned store's ranks write PLY pieces: another format is refused in one line.
    parts = os.path.join(work, "parts.store")
    run(binary, "ingest", "--input", volume[:-4] + ".nhdr", "--store", parts, "--partitions", "2")
    refused = subprocess.run([binary, "query", "--store", parts, "--iso", "128", "--out",
                              os.path.join(work, "parts.stl")], capture_output=True, text=True)
    if refused.returncode == 0 or len(refused.stderr.splitlines()) != 1:
        failures.append("an STL from a partitioned store: exit %d, %r" % (refused.returncode, refused.stderr))
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
