"""Shared helpers of the voxstore module's tests: the CLI to compare against, and a PLY reader."""
import json
import os
import subprocess

import numpy as np
import pytest

import voxstore

BINARY = os.environ.get("VOXSTORE_BINARY", "voxstore")


def cli(*args, check=True):
    """Runs the voxstore command line; returns the CompletedProcess (text)."""
    done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"voxstore {' '.join(map(str, args))}: {done.stderr}")
    return done


def cli_json(*args):
    return json.loads(cli(*args).stdout)


def read_ply(path):
    """(vertices N x 3, faces M x 3, normals N x 3 or None) of a binary little-endian PLY, read
    with numpy from its header's declarations (independent of the library's writer)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    assert header[0] == "ply" and header[1] == "format binary_little_endian 1.0"
    elements, current = [], None
    for line in header[2:]:
        words = line.split()
        if words[0] == "element":
            current = (words[1], int(words[2]), [])
            elements.append(current)
        elif words[0] == "property":
            current[2].append(words[1:])
    types = {"float": "<f4", "uchar": "u1", "int": "<i4", "uint": "<u4"}
    offset, out = end, {}
    for name, count, props in elements:
        if props[0][0] == "list":
            _, count_type, index_type, _ = props[0]
            dtype = np.dtype([("n", types[count_type]), ("i", types[index_type], 3)])
            rows = np.frombuffer(data, dtype, count, offset)
            assert (rows["n"] == 3).all()
            out[name] = rows["i"]
        else:
            dtype = np.dtype([(p[1], types[p[0]]) for p in props])
            rows = np.frombuffer(data, dtype, count, offset)
            out[name] = rows
        offset += dtype.itemsize * count
    assert offset == len(data)
    vertex = out["vertex"]
    vertices = np.stack([vertex["x"], vertex["y"], vertex["z"]], axis=1)
    normals = None
    if "nx" in vertex.dtype.names:
        normals = np.stack([vertex["nx"], vertex["ny"], vertex["nz"]], axis=1)
    return vertices, out["face"], normals


def sphere(shape, dtype):
    """A distance field around the centre of a (z, y, x) grid, scaled into dtype's range."""
    z, y, x = np.indices(shape, dtype=np.float64)
    c = [(n - 1) / 2 for n in shape]
    d = np.sqrt((z - c[0]) ** 2 + (y - c[1]) ** 2 + (x - c[2]) ** 2)
    u = 1 - d / d.max()
    if np.dtype(dtype).kind == "f":
        return u.astype(dtype)
    info = np.iinfo(dtype)
    return np.round(info.min + u * (float(info.max) - info.min)).astype(dtype)


def write_raw(directory, name, volume):
    """volume as a raw file the CLI reads (the _XxYxZ_type naming convention)."""
    nz, ny, nx = volume.shape
    path = os.path.join(directory, f"{name}_{nx}x{ny}x{nz}_{volume.dtype.name}.raw")
    volume.astype(volume.dtype.newbyteorder("<")).tofile(path)
    return path


@pytest.fixture
def tmp(tmp_path):
    return str(tmp_path)


@pytest.fixture
def sphere_store(tmp):
    """A store with t = 0 and t = 3 of uint8 spheres ingested through the module, and the raw file of t = 0."""
    volume = sphere((24, 20, 18), np.uint8)
    store = voxstore.Store.create(os.path.join(tmp, "s.vox"))
    store.ingest(volume, timestep=0)
    store.ingest(255 - volume, timestep=3)
    return store, volume
