"""Meshes and counts out: equal to the CLI's, to brute force and to VTK's flying edges, zero-copy, valid after
the Store."""
import gc
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import voxstore
from conftest import cli, cli_json, read_ply, sphere, write_raw


@pytest.fixture
def cli_store(tmp):
    """The same uint8 volume ingested by the module and by the CLI."""
    volume = np.asarray(voxstore.synth("marschner-lobb", (26, 22, 20), "uint8"))
    raw = write_raw(tmp, "ml", volume)
    cli_path = os.path.join(tmp, "cli.vox")
    cli("ingest", "--store", cli_path, "--input", raw, "--timestep", 5)
    store = voxstore.Store.create(os.path.join(tmp, "ours.vox"))
    store.ingest(volume, timestep=5)
    return store, cli_path, volume


def brute_force_active_cells(volume, iso):
    """Cells with vmin < iso <= vmax over their eight corners (DESIGN.md's convention)."""
    v = volume.astype(np.float64)
    corners = [v[z:z + v.shape[0] - 1, y:y + v.shape[1] - 1, x:x + v.shape[2] - 1]
               for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    lo, hi = np.minimum.reduce(corners), np.maximum.reduce(corners)
    return int(((lo < iso) & (iso <= hi)).sum())


@pytest.mark.parametrize("normals", [False, True])
def test_a_mesh_equals_the_cli_ply_of_the_same_step_and_isovalue(tmp, cli_store, normals):
    store, cli_path, _ = cli_store
    ply = os.path.join(tmp, "cli.ply")
    cli("query", "--store", cli_path, "--timestep", 5, "--iso", 100, "--out", ply, *(["--normals"] if normals else []))
    vertices, faces, cli_normals = read_ply(ply)
    mesh = store.query(5, 100, normals=normals)
    assert mesh.vertices.dtype == np.float32 and mesh.vertices.shape == (len(vertices), 3)
    assert mesh.faces.dtype == np.uint32 and mesh.faces.shape == (len(faces), 3)
    np.testing.assert_array_equal(mesh.vertices, vertices)
    np.testing.assert_array_equal(mesh.faces, faces)
    if normals:
        np.testing.assert_array_equal(mesh.normals, cli_normals)
    else:
        assert mesh.normals is None and cli_normals is None
    # Mesh.to_ply writes the CLI's file, byte for byte.
    ours = os.path.join(tmp, "ours.ply")
    mesh.to_ply(ours)
    with open(ours, "rb") as a, open(ply, "rb") as b:
        assert a.read() == b.read()


def test_counts_equal_brute_force_the_mesh_and_the_cli_json(cli_store):
    store, cli_path, volume = cli_store
    isos = [40.0, 100.0, 180.5]
    counts = store.count(5, isos)
    done = cli("query", "--store", cli_path, "--timestep", 5, "--iso", ",".join(map(repr, isos)), "--count-only",
               "--json")
    theirs = [json.loads(line) for line in done.stdout.splitlines()]
    assert len(counts) == len(theirs) == 3
    for iso, ours, cli_line in zip(isos, counts, theirs):
        assert set(ours) == set(cli_line)
        assert set(ours["seconds"]) == set(cli_line["seconds"])
        for key in ("timestep", "iso", "active_metacells", "active_cells", "triangles", "vertices", "active_bytes",
                    "ranges"):
            assert ours[key] == cli_line[key], key
        assert ours["active_cells"] == brute_force_active_cells(volume, iso)
        mesh = store.query(5, iso)
        assert ours["triangles"] == mesh.triangle_count and ours["vertices"] == mesh.vertex_count
    assert store.count(5, 100)[0]["triangles"] == counts[1]["triangles"]


def test_the_arrays_view_the_engines_buffers_and_outlive_the_store(sphere_store):
    store, _ = sphere_store
    mesh = store.query(0, 128, normals=True)
    for array in (mesh.vertices, mesh.faces, mesh.normals):
        assert not array.flags.owndata
        assert type(array.base).__name__ == "PyCapsule"
    assert mesh.vertices.base is mesh.faces.base is mesh.normals.base  # one owner: the engine's mesh
    copies = [mesh.vertices.copy(), mesh.faces.copy(), mesh.normals.copy()]
    vertices, faces, normals = mesh.vertices, mesh.faces, mesh.normals
    store.close()
    del store, mesh, sphere_store
    gc.collect()
    np.testing.assert_array_equal(vertices, copies[0])
    np.testing.assert_array_equal(faces, copies[1])
    np.testing.assert_array_equal(normals, copies[2])
    assert faces.max() < len(vertices)


def test_an_isovalue_above_every_sample_gives_an_empty_mesh(sphere_store):
    store, volume = sphere_store
    mesh = store.query(0, float(volume.max()) + 1)
    assert mesh.vertices.shape == (0, 3) and mesh.faces.shape == (0, 3)
    assert store.count(0, [255])[0]["active_cells"] == 0


def test_bad_input_raises_the_cli_message_never_crashes(tmp, sphere_store):
    store, _ = sphere_store
    path = store.path
    missing = cli("query", "--store", path, "--timestep", 7, "--iso", 100, check=False)
    with pytest.raises(voxstore.NotFoundError) as error:
        store.query(7, 100)
    assert missing.returncode != 0 and missing.stderr.strip() == "voxstore query: " + str(error.value)
    assert str(error.value) == f"store {path}: no time step 7 (has 0, 3)"
    with pytest.raises(voxstore.InvalidArgumentError, match="nan"):
        store.query(0, float("nan"))
    with pytest.raises(voxstore.InvalidArgumentError):
        store.count(0, [100, 300])  # 300 is outside uint8
    with pytest.raises(voxstore.InvalidArgumentError, match="io 'fast': expected direct, mmap or buffered"):
        store.query(0, 100, io="fast")
    with pytest.raises(TypeError):
        store.query("zero", 100)
    with pytest.raises(TypeError):
        store.count(0, ["a"])
    with pytest.raises(voxstore.NotFoundError, match="not a voxstore store"):
        voxstore.Store.open(os.path.join(tmp, "nothing"))
    with pytest.raises(voxstore.InvalidArgumentError, match="expected a path ending in .ply"):
        store.query(0, 100).to_ply(os.path.join(tmp, "mesh.stl"))
    store.close()
    for call in (lambda: store.query(0, 100), lambda: store.info(), lambda: store.timesteps,
                 lambda: store.ingest(sphere((4, 4, 4), np.uint8))):
        with pytest.raises(voxstore.InvalidArgumentError, match="is closed"):
            call()


def test_info_has_the_fields_of_info_json_and_verify_finds_damage(sphere_store):
    store, _ = sphere_store
    theirs = json.loads(cli("info", "--store", store.path, "--json").stdout)
    ours = store.info()
    assert ours == theirs
    assert store.info(3)["timesteps"][0]["timestep"] == 3
    assert store.timesteps == [0, 3]
    store.verify()
    directory = os.path.join(store.path, ours["timesteps"][0]["directory"])
    brick = max((os.path.join(directory, f) for f in os.listdir(directory)), key=os.path.getsize)
    with open(brick, "r+b") as f:
        f.seek(os.path.getsize(brick) // 2)
        byte = f.read(1)
        f.seek(-1, os.SEEK_CUR)
        f.write(bytes([byte[0] ^ 0xFF]))
    with pytest.raises(voxstore.CorruptionError) as error:
        store.verify()
    done = cli("info", "--store", store.path, "--verify", check=False)
    assert done.stderr.strip() == "voxstore info: " + str(error.value)
    store.verify(3)  # the other step is intact


@pytest.mark.parametrize("extension", ["stl", "obj", "glb"])
def test_mesh_save_writes_the_cli_file_of_every_format(tmp, cli_store, extension):
    store, cli_path, _ = cli_store
    theirs = os.path.join(tmp, f"cli.{extension}")
    cli("query", "--store", cli_path, "--timestep", 5, "--iso", 150, "--out", theirs)
    ours = os.path.join(tmp, f"ours.{extension}")
    store.query(5, 150).save(ours)
    with open(ours, "rb") as a, open(theirs, "rb") as b:
        assert a.read() == b.read()


def test_mesh_counts_equal_vtk_flying_edges(tmp):
    """Triangle and vertex counts against vtkFlyingEdges3D (DESIGN.md's reference), where VTK is installed."""
    pytest.importorskip("vtk")
    volume = np.asarray(voxstore.synth("marschner-lobb", (30, 26, 22), "uint16"))
    raw = write_raw(tmp, "ml", volume)
    store = voxstore.Store.create(os.path.join(tmp, "fe.vox"))
    store.ingest(volume)
    script = os.path.join(os.path.dirname(__file__), "..", "..", "bench", "vtk_flying_edges_check.py")
    isos = [20000, 32768, 45000]
    nz, ny, nx = volume.shape
    done = subprocess.run([sys.executable, script, "--raw", raw, "--dims", f"{nx},{ny},{nz}", "--type", "uint16",
                           *[a for iso in isos for a in ("--iso", str(iso))]], capture_output=True, text=True,
                          check=True)
    for line, iso in zip(done.stdout.splitlines(), isos):
        fe = json.loads(line)
        mesh = store.query(0, iso)
        assert mesh.triangle_count > 0
        assert (mesh.triangle_count, mesh.vertex_count) == (fe["triangles"], fe["vertices"]), iso


def test_world_units_equal_the_cli_and_info_shows_the_sources_frame(tmp):
    nib = pytest.importorskip("nibabel", reason="python3-nibabel is not installed")
    volume = np.asarray(voxstore.synth("marschner-lobb", (26, 22, 20), "uint8"))  # [z, y, x]
    affine = np.array([[0, -1.5, 0, 30], [0.9, 0, 0, -12], [0, 0, 2.0, 4], [0, 0, 0, 1]])
    path = os.path.join(tmp, "ml.nii")
    nib.save(nib.Nifti1Image(volume.transpose(), affine), path)  # nibabel indexes [x, y, z]
    store = voxstore.Store.create(os.path.join(tmp, "world.vox"))
    store.ingest(path, timestep=0)
    info = store.info()
    assert info["world"]["space"] == "RAS"
    np.testing.assert_allclose(np.reshape(info["world"]["voxel_to_world"], (3, 4)), affine[:3])
    assert info["world"] == cli_json("info", "--store", store.path, "--json")["world"]
    ply = os.path.join(tmp, "world.ply")
    cli("query", "--store", store.path, "--iso", 100, "--units", "world", "--normals", "--out", ply)
    vertices, faces, normals = read_ply(ply)
    mesh = store.query(0, 100, normals=True, units="world")
    np.testing.assert_array_equal(mesh.vertices, vertices)
    np.testing.assert_array_equal(mesh.faces, faces)
    np.testing.assert_array_equal(mesh.normals, normals)
    voxel = store.query(0, 100)
    np.testing.assert_allclose(mesh.vertices, voxel.vertices @ affine[:3, :3].T + affine[:3, 3], atol=1e-4)
    with pytest.raises(voxstore.InvalidArgumentError, match="units 'feet'"):
        store.query(0, 100, units="feet")
